//! `engine schema [--out FILE]`: print the JSON Schema of the YAML model file.

use std::path::PathBuf;

use clap::Args;
use engine::diag::Error;

/// The long help of `engine schema`.
pub const LONG_ABOUT: &str = "Print the JSON Schema (draft 2020-12) of the YAML model file.\n\n\
The schema describes every key of a model file with its type and meaning; editors use it for \
completion and checking as you type. With the YAML language server, put\n\n    \
# yaml-language-server: $schema=<path or URL of model.schema.json>\n\n\
on the first line of a model file. The repository ships the same schema as \
docs/model.schema.json; docs/model-reference.md explains every key.";

#[derive(Args, Debug)]
pub struct SchemaArgs {
    /// Output file [default: standard output]
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(a: &SchemaArgs) -> Result<(), Error> {
    let text = engine::load::yaml::schema_text();
    match &a.out {
        None => print!("{text}"),
        Some(path) => engine::output::write_atomic(path, text.as_bytes())?,
    }
    Ok(())
}
