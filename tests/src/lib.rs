//! Helpers shared by the end-to-end tests: locating the repository's model files, loading
//! and compiling models with parameter overrides, and small signal measurements on results.

use std::path::{Path, PathBuf};

use engine::model::Model;

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A path relative to the repository root.
pub fn repo_path(rel: &str) -> PathBuf {
    repo_root().join(rel)
}

/// Every shipped model file in YAML under `models/` (not the side files of URDF models).
pub fn shipped_models() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        let mut entries: Vec<_> = rd.filter_map(Result::ok).map(|e| e.path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out);
            } else if matches!(p.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"))
                // `X.urdf.yaml` is the side file of a URDF model, not a model of its own
                && !p.file_stem().is_some_and(|s| s.to_string_lossy().ends_with(".urdf"))
            {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&repo_path("models"), &mut out);
    out
}

/// Load and compile a model file, overriding global parameters (as `--set name=value`).
pub fn compile_with(path: &Path, set: &[(&str, &str)]) -> Model {
    let set: Vec<String> = set.iter().map(|(n, v)| format!("{n}={v}")).collect();
    engine::pipeline::load_model(path, &set).unwrap_or_else(|e| panic!("{}", e.render()))
}

/// Compile a model from YAML text (for error tests and small synthetic models).
pub fn compile_text(text: &str) -> Result<Model, engine::diag::Error> {
    let src = engine::diag::SourceFile::new("model.yaml", text.to_string());
    let spec = engine::load::yaml::parse(&src)?;
    engine::compile::compile(&spec)
}

/// Times of upward zero crossings of `x` (linear interpolation between samples).
pub fn upward_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 1..x.len() {
        if x[k - 1] < 0.0 && x[k] >= 0.0 {
            let f = x[k - 1] / (x[k - 1] - x[k]);
            out.push(t[k - 1] + f * (t[k] - t[k - 1]));
        }
    }
    out
}

/// Local maxima of `x` refined by a parabola through the three samples around each.
pub fn peaks(t: &[f64], x: &[f64]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for k in 1..x.len().saturating_sub(1) {
        if x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0 {
            let (a, b, c) = (x[k - 1], x[k], x[k + 1]);
            let den = a - 2.0 * b + c;
            let d = if den == 0.0 { 0.0 } else { 0.5 * (a - c) / den };
            let h = t[k] - t[k - 1];
            out.push((t[k] + d * h, b - 0.25 * (a - c) * d));
        }
    }
    out
}
