//! No import cycles between the files of the engine library and of the `engine` command.
//!
//! Every `use` item and every path in code (`crate::a::b::f()`, `super::x::T`) of every `.rs`
//! file, at any depth (inline modules, function bodies), is resolved to the module file it names — `crate::a::b::C` to the deepest of
//! `a/b.rs`, `a/b/mod.rs`, `a.rs`, `a/mod.rs` that exists — and the graph of those file-level
//! modules must be acyclic. Declaring a submodule (`mod x;`) is not an import: a parent may
//! declare and re-export its children, but a child that imports its parent while the parent
//! imports it is a cycle. Test code (`#[cfg(test)]` modules and imports, inline or in files of
//! their own) is left out: a test builds its fixtures from whatever modules it needs.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use syn::visit::Visit;

/// A module as the path of its segments from the crate root (`[]` for `lib.rs`/`main.rs`).
type ModPath = Vec<String>;

/// The module path of the file `rel` (relative to the crate's `src/`).
fn module_of(rel: &Path) -> ModPath {
    let mut segs: Vec<String> = rel
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    let last = segs.pop().expect("a file name");
    let stem = last.strip_suffix(".rs").expect("a .rs file");
    if !(segs.is_empty() && (stem == "lib" || stem == "main")) && stem != "mod" {
        segs.push(stem.to_string());
    }
    segs
}

/// Every module file under `src` with its source.
fn module_files(src: &Path) -> BTreeMap<ModPath, (PathBuf, String)> {
    fn walk(dir: &Path, src: &Path, out: &mut BTreeMap<ModPath, (PathBuf, String)>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, src, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let text = std::fs::read_to_string(&p).unwrap();
                let m = module_of(p.strip_prefix(src).unwrap());
                assert!(out.insert(m.clone(), (p, text)).is_none(), "{m:?} twice");
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, src, &mut out);
    out
}

/// Whether an item is compiled for tests only (`#[cfg(test)]`).
fn test_only(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| match &a.meta {
        syn::Meta::List(l) => l.path.is_ident("cfg") && l.tokens.to_string() == "test",
        _ => false,
    })
}

/// The import paths of one file, each with the inline-module path it appears in, and the
/// file modules it declares for tests only.
#[derive(Default)]
struct Uses {
    inline: Vec<String>,
    found: Vec<(Vec<String>, Vec<String>)>,
    test_children: Vec<String>,
}

impl Uses {
    fn tree(&mut self, prefix: &mut Vec<String>, t: &syn::UseTree) {
        match t {
            syn::UseTree::Path(p) => {
                prefix.push(p.ident.to_string());
                self.tree(prefix, &p.tree);
                prefix.pop();
            }
            syn::UseTree::Name(n) => {
                prefix.push(n.ident.to_string());
                self.found.push((self.inline.clone(), prefix.clone()));
                prefix.pop();
            }
            syn::UseTree::Rename(r) => {
                prefix.push(r.ident.to_string());
                self.found.push((self.inline.clone(), prefix.clone()));
                prefix.pop();
            }
            syn::UseTree::Glob(_) => self.found.push((self.inline.clone(), prefix.clone())),
            syn::UseTree::Group(g) => {
                for t in &g.items {
                    self.tree(prefix, t);
                }
            }
        }
    }
}

impl<'ast> Visit<'ast> for Uses {
    fn visit_item_use(&mut self, u: &'ast syn::ItemUse) {
        let mut prefix = Vec::new();
        if u.leading_colon.is_none() && !test_only(&u.attrs) {
            self.tree(&mut prefix, &u.tree);
        }
    }
    fn visit_path(&mut self, p: &'ast syn::Path) {
        // `resolve` keeps those that name a module of the crate
        if p.leading_colon.is_none() {
            let segs = p.segments.iter().map(|s| s.ident.to_string()).collect();
            self.found.push((self.inline.clone(), segs));
        }
        syn::visit::visit_path(self, p);
    }
    // `pub(super)` names who may see an item, not what it uses
    fn visit_vis_restricted(&mut self, _: &'ast syn::VisRestricted) {}
    fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
        if test_only(&m.attrs) {
            if m.content.is_none() && self.inline.is_empty() {
                self.test_children.push(m.ident.to_string());
            }
            return;
        }
        self.inline.push(m.ident.to_string());
        syn::visit::visit_item_mod(self, m);
        self.inline.pop();
    }
}

/// The module file an import path names, seen from module `at` of file module `file`, or
/// `None` when it leaves the crate.
fn resolve(
    modules: &BTreeSet<ModPath>,
    file: &ModPath,
    at: &[String],
    path: &[String],
) -> Option<ModPath> {
    let mut here: ModPath = file.iter().chain(at).cloned().collect();
    let mut rest = path;
    let mut absolute: ModPath = match rest.first().map(String::as_str) {
        Some("crate") => {
            rest = &rest[1..];
            Vec::new()
        }
        Some("self" | "super") => {
            while let Some(s) = rest.first() {
                match s.as_str() {
                    "self" => {}
                    "super" => {
                        here.pop()?;
                    }
                    _ => break,
                }
                rest = &rest[1..];
            }
            here
        }
        // a child module of the current file used by its bare name (2018 paths)
        Some(first)
            if at.is_empty() && modules.contains(&[file.clone(), vec![first.into()]].concat()) =>
        {
            file.clone()
        }
        _ => return None,
    };
    let mut deepest = absolute.clone();
    for s in rest {
        absolute.push(s.clone());
        if modules.contains(&absolute) {
            deepest.clone_from(&absolute);
        }
    }
    // inline modules resolve to the file that holds them
    while !modules.contains(&deepest) {
        deepest.pop()?;
    }
    Some(deepest)
}

/// The import graph of one crate: module file → module files it imports (test code left
/// out).
fn import_graph(src: &Path) -> BTreeMap<ModPath, BTreeSet<ModPath>> {
    let files = module_files(src);
    let modules: BTreeSet<ModPath> = files.keys().cloned().collect();
    let mut graph = BTreeMap::new();
    let mut test_files: BTreeSet<ModPath> = BTreeSet::new();
    for (m, (path, text)) in &files {
        let ast = syn::parse_file(text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut uses = Uses::default();
        uses.visit_file(&ast);
        test_files.extend(
            uses.test_children
                .iter()
                .map(|c| [m.clone(), vec![c.clone()]].concat()),
        );
        let targets: BTreeSet<ModPath> = uses
            .found
            .iter()
            .filter_map(|(at, p)| resolve(&modules, m, at, p))
            .filter(|t| t != m)
            .collect();
        graph.insert(m.clone(), targets);
    }
    // a test-only file module and everything below it
    graph.retain(|m, _| !test_files.iter().any(|t| m.starts_with(t)));
    graph
}

/// A cycle of the graph (its nodes in order, the first repeated at the end), if any.
fn find_cycle<N: Ord + Clone>(graph: &BTreeMap<N, BTreeSet<N>>) -> Option<Vec<N>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        Open,
        Done,
    }
    fn dfs<N: Ord + Clone>(
        n: &N,
        graph: &BTreeMap<N, BTreeSet<N>>,
        marks: &mut BTreeMap<N, Mark>,
        stack: &mut Vec<N>,
    ) -> Option<Vec<N>> {
        marks.insert(n.clone(), Mark::Open);
        stack.push(n.clone());
        for t in graph.get(n).into_iter().flatten() {
            match marks.get(t) {
                Some(Mark::Open) => {
                    let start = stack.iter().position(|s| s == t).expect("on the stack");
                    let mut c = stack[start..].to_vec();
                    c.push(t.clone());
                    return Some(c);
                }
                Some(Mark::Done) => {}
                None => {
                    if let Some(c) = dfs(t, graph, marks, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        marks.insert(n.clone(), Mark::Done);
        None
    }
    let mut marks = BTreeMap::new();
    for n in graph.keys() {
        if !marks.contains_key(n)
            && let Some(c) = dfs(n, graph, &mut marks, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

/// The groups of modules that import each other (strongly connected components with more
/// than one module), for the failure message.
fn entangled<N: Ord + Clone>(graph: &BTreeMap<N, BTreeSet<N>>) -> Vec<BTreeSet<N>> {
    let reach = |from: &N| {
        let mut seen = BTreeSet::new();
        let mut todo = vec![from.clone()];
        while let Some(n) = todo.pop() {
            for t in graph.get(&n).into_iter().flatten() {
                if seen.insert(t.clone()) {
                    todo.push(t.clone());
                }
            }
        }
        seen
    };
    let reachable: BTreeMap<&N, BTreeSet<N>> = graph.keys().map(|n| (n, reach(n))).collect();
    let mut groups: Vec<BTreeSet<N>> = Vec::new();
    for n in graph.keys() {
        if !reachable[n].contains(n) || groups.iter().any(|g| g.contains(n)) {
            continue;
        }
        groups.push(
            reachable[n]
                .iter()
                .filter(|m| reachable[*m].contains(n))
                .cloned()
                .collect(),
        );
    }
    groups
}

fn assert_acyclic(src: &str) {
    let root = engine_tests::repo_path(src);
    let graph = import_graph(&root);
    assert!(graph.len() > 5, "{} modules in {src}", graph.len());
    let name = |m: &ModPath| {
        if m.is_empty() {
            "<root>".into()
        } else {
            m.join("/")
        }
    };
    if let Some(c) = find_cycle(&graph) {
        let cycle: Vec<String> = c.iter().map(name).collect();
        let groups: Vec<String> = entangled(&graph)
            .iter()
            .map(|g| g.iter().map(name).collect::<Vec<_>>().join(", "))
            .collect();
        panic!(
            "import cycle in {src}: {}\nmodules importing each other:\n  {}",
            cycle.join(" → "),
            groups.join("\n  ")
        );
    }
}

#[test]
fn the_engine_library_has_no_import_cycle() {
    assert_acyclic("engine/src");
}

#[test]
fn the_engine_command_has_no_import_cycle() {
    assert_acyclic("engine/cli/src");
}

/// The mechanics are independent of the file formats: nothing under `mechanics` imports the
/// specification (the coordinates and quantities they share live in `coords`).
#[test]
fn the_mechanics_do_not_import_the_specification() {
    let graph = import_graph(&engine_tests::repo_path("engine/src"));
    let spec = path("spec");
    for (m, targets) in &graph {
        if m.first().is_some_and(|s| s == "mechanics") {
            assert!(!targets.contains(&spec), "{} imports spec", m.join("/"));
        }
    }
}

fn path(s: &str) -> ModPath {
    s.split('/')
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect()
}

#[test]
fn module_paths_of_files() {
    assert_eq!(module_of(Path::new("lib.rs")), path(""));
    assert_eq!(module_of(Path::new("contact/mod.rs")), path("contact"));
    assert_eq!(
        module_of(Path::new("contact/element.rs")),
        path("contact/element")
    );
    assert_eq!(
        module_of(Path::new("contact/wheelset_contact/hand_derived.rs")),
        path("contact/wheelset_contact/hand_derived")
    );
}

/// The resolution and the cycle search on synthetic sources: a child that imports its parent
/// (through `super::`) while the parent imports it is found, through an inline module too;
/// imports of other crates and of the file's own inline modules are not edges.
#[test]
fn cycles_of_synthetic_sources_are_found() {
    let dir = tempfile::tempdir().unwrap();
    let put = |rel: &str, text: &str| {
        let p = dir.path().join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    };
    put("lib.rs", "pub mod a;\npub mod b;\nuse std::fmt;\n");
    put(
        "a/mod.rs",
        "mod kernel;\npub use self::kernel::Thing;\n#[cfg(test)]\nmod tests;\n",
    );
    // test code importing back is no cycle
    put(
        "a/tests.rs",
        "use super::kernel::Thing;\nuse crate::a::Other;\n",
    );
    put(
        "b.rs",
        "pub mod helper { pub fn f() {} }\nuse self::helper::f;\n\
         #[cfg(test)]\nmod tests { use crate::a::kernel::Thing; }\n",
    );
    // visibility restrictions are no imports
    put(
        "a/kernel.rs",
        "pub(super) struct Thing;\npub(crate) fn g() {}\nuse crate::b::helper::f;\n",
    );
    let g = import_graph(dir.path());
    assert!(!g.contains_key(&path("a/tests")));
    assert_eq!(g[&path("a")], BTreeSet::from([path("a/kernel")]));
    assert_eq!(g[&path("a/kernel")], BTreeSet::from([path("b")]));
    assert!(
        g[&path("b")].is_empty(),
        "own inline module: {:?}",
        g[&path("b")]
    );
    assert!(g[&path("")].is_empty());
    assert_eq!(find_cycle(&g), None);

    // the child imports its parent: a ↔ a/kernel
    put(
        "a/kernel.rs",
        "pub struct Thing;\nfn f() { use super::Other; }\n",
    );
    let g = import_graph(dir.path());
    let c = find_cycle(&g).expect("a cycle");
    assert_eq!(c.first(), c.last());
    assert!(
        c.contains(&path("a")) && c.contains(&path("a/kernel")),
        "{c:?}"
    );

    // a path in code is an import too: a/kernel calls into a
    put(
        "a/kernel.rs",
        "pub struct Thing;\nfn f() -> u8 { crate::a::other() }\n",
    );
    let g = import_graph(dir.path());
    assert!(g[&path("a/kernel")].contains(&path("a")), "{g:?}");
    assert!(find_cycle(&g).is_some());

    // a longer one through a grouped import in an inline module: b → a/kernel → b
    put(
        "a/kernel.rs",
        "pub struct Thing;\nuse crate::b::helper::f;\n",
    );
    put(
        "b.rs",
        "pub mod helper { pub fn f() {} }\nmod inner { use crate::{a::kernel::Thing, b}; }\n",
    );
    let g = import_graph(dir.path());
    let c = find_cycle(&g).expect("a cycle");
    assert_eq!(c.len(), 3, "{c:?}");
}

#[test]
fn find_cycle_on_small_graphs() {
    let g = |edges: &[(u8, u8)]| {
        let mut m: BTreeMap<u8, BTreeSet<u8>> = BTreeMap::new();
        for &(a, b) in edges {
            m.entry(a).or_default().insert(b);
            m.entry(b).or_default();
        }
        m
    };
    assert_eq!(find_cycle(&g(&[(1, 2), (2, 3), (1, 3)])), None);
    assert_eq!(
        find_cycle(&g(&[(1, 2), (2, 3), (3, 1)])),
        Some(vec![1, 2, 3, 1])
    );
    assert_eq!(
        find_cycle(&g(&[(1, 2), (3, 4), (4, 3)])),
        Some(vec![3, 4, 3])
    );
}
