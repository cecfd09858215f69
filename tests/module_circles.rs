//! No import circles among the library's files: every `crate::`, `super::`
//! and `self::` path of a file under `src/` is resolved to the file of the
//! module it names (a `use a::{b, c}` group expanded one level), a module's
//! own children are not counted as its imports, and the strongly connected
//! sets of the resulting graph (Tarjan) must all be single files. The same
//! holds between the top-level modules (folders).
//!
//! The parse is textual (comments removed, string contents not). It does
//! not see paths inside nested `use` groups (`a::{b::{c, d}}`), paths that
//! name the crate root itself (`crate::Result`), or imports written without
//! `crate::`/`super::`/`self::`; the library writes its imports in the
//! forms it sees, and the second test shows a circle of those forms found.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Module = Vec<String>;

/// Every `.rs` file under `dir` as its module path (relative to `root`).
fn modules(root: &Path, dir: &Path, out: &mut BTreeMap<Module, String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            modules(root, &path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let rel = path.strip_prefix(root).unwrap().with_extension("");
            let mut m: Module = rel.iter().map(|c| c.to_string_lossy().into_owned()).collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            out.insert(m, std::fs::read_to_string(&path).unwrap());
        }
    }
}

/// The text without `//` comments (doc comments included).
fn strip_comments(src: &str) -> String {
    src.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The paths `crate::a::b`, `super::x`, `self::y` of `src` as (root word,
/// segments), with `use p::{a, b::c}` groups expanded one level.
fn paths(src: &str) -> Vec<(String, Vec<String>)> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts = ["crate", "super", "self"]
            .into_iter()
            .find(|w| chars[i..].iter().take(w.len()).copied().eq(w.chars()));
        let boundary = i == 0 || !is_ident(chars[i - 1]);
        let Some(word) = starts.filter(|_| boundary) else {
            i += 1;
            continue;
        };
        let mut j = i + word.len();
        let mut segments = Vec::new();
        let mut group = None;
        while chars[j..].starts_with(&[':', ':']) {
            j += 2;
            if chars.get(j) == Some(&'{') {
                let close = (j..chars.len()).find(|&k| chars[k] == '}').unwrap_or(chars.len());
                group = Some(chars[j + 1..close].iter().collect::<String>());
                j = close;
                break;
            }
            let start = j;
            while j < chars.len() && is_ident(chars[j]) {
                j += 1;
            }
            if j == start {
                break;
            }
            segments.push(chars[start..j].iter().collect::<String>());
        }
        if !segments.is_empty() || group.is_none() {
            out.push((word.to_string(), segments.clone()));
        }
        if let Some(g) = group {
            for item in g.split(',') {
                let item = item.split(" as ").next().unwrap().trim();
                if item.is_empty() || item == "self" || item.contains('{') {
                    continue;
                }
                let mut p = segments.clone();
                p.extend(item.split("::").map(|s| s.trim().to_string()));
                out.push((word.to_string(), p));
            }
        }
        i = j.max(i + 1);
    }
    out
}

/// The module a path names: its longest prefix that is a file.
fn resolve(mods: &BTreeMap<Module, String>, mut path: Module) -> Option<Module> {
    while !path.is_empty() {
        if mods.contains_key(&path) {
            return Some(path);
        }
        path.pop();
    }
    None
}

/// The import edges between files (a module's own children excluded).
fn edges(mods: &BTreeMap<Module, String>) -> BTreeMap<Module, BTreeSet<Module>> {
    let mut edges: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (m, src) in mods {
        let e = edges.entry(m.clone()).or_default();
        for (word, segments) in paths(&strip_comments(src)) {
            // `super` names the parent module, `self` the module itself
            // (for a file and for a folder's mod.rs alike).
            let mut base: Module = match word.as_str() {
                "crate" => Vec::new(),
                "super" => m[..m.len().saturating_sub(1)].to_vec(),
                _ => m.clone(),
            };
            let mut segs = segments.as_slice();
            while let Some(rest) = segs.strip_prefix(&["super".to_string()]) {
                base.pop();
                segs = rest;
            }
            base.extend(segs.iter().cloned());
            if let Some(t) = resolve(mods, base)
                && !t.is_empty()
                && t != *m
                && !t.starts_with(m)
            {
                e.insert(t);
            }
        }
    }
    edges
}

/// The strongly connected sets of more than one node (Tarjan).
fn circles(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<Module>> {
    struct State<'a> {
        edges: &'a BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<&'a Module, usize>,
        low: BTreeMap<&'a Module, usize>,
        stack: Vec<&'a Module>,
        on: BTreeSet<&'a Module>,
        out: Vec<Vec<Module>>,
    }
    fn visit<'a>(v: &'a Module, s: &mut State<'a>) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on.insert(v);
        for w in &s.edges[v] {
            if !s.index.contains_key(w) {
                visit(w, s);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on.remove(w);
                comp.push(w.clone());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !s.index.contains_key(v) {
            visit(v, &mut s);
        }
    }
    s.out
}

fn graph_of(root: &Path) -> BTreeMap<Module, BTreeSet<Module>> {
    let mut mods = BTreeMap::new();
    modules(root, root, &mut mods);
    edges(&mods)
}

fn folders(files: &BTreeMap<Module, BTreeSet<Module>>) -> BTreeMap<Module, BTreeSet<Module>> {
    let room = |m: &Module| -> Module { m.first().map_or(vec!["lib".into()], |f| vec![f.clone()]) };
    let mut rooms: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (v, ws) in files {
        rooms.entry(room(v)).or_default();
        for w in ws {
            rooms.entry(room(w)).or_default();
            if room(v) != room(w) {
                rooms.get_mut(&room(v)).unwrap().insert(room(w));
            }
        }
    }
    rooms
}

fn names(c: &[Module]) -> String {
    let mut v: Vec<String> = c.iter().map(|m| m.join("::")).collect();
    v.sort();
    v.join(", ")
}

#[test]
fn the_library_has_no_import_circles() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = graph_of(&root);
    assert!(files.len() > 50, "only {} files found under {root:?}", files.len());
    let by_file: Vec<String> = circles(&files).iter().map(|c| names(c)).collect();
    let by_folder: Vec<String> = circles(&folders(&files)).iter().map(|c| names(c)).collect();
    assert!(
        by_file.is_empty() && by_folder.is_empty(),
        "import circles between files: {by_file:#?}; between folders: {by_folder:#?}"
    );
}

/// The check finds a circle when there is one: a small tree written here
/// with a → b → a between files and between two folders.
#[test]
fn a_circle_is_found() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    std::fs::create_dir_all(src.join("x")).unwrap();
    std::fs::create_dir_all(src.join("y")).unwrap();
    std::fs::write(src.join("lib.rs"), "pub mod x;\npub mod y;\n").unwrap();
    std::fs::write(src.join("x/mod.rs"), "pub mod a;\npub mod b;\n").unwrap();
    std::fs::write(
        src.join("x/a.rs"),
        "use super::b::B; // a comment naming crate::y::c is not an edge\npub struct A;\n",
    )
    .unwrap();
    std::fs::write(src.join("x/b.rs"), "use crate::x::{a::A, self};\npub struct B;\n").unwrap();
    std::fs::write(src.join("y/mod.rs"), "pub mod c;\n").unwrap();
    std::fs::write(src.join("y/c.rs"), "pub fn f() -> crate::x::a::A { crate::x::a::A }\n").unwrap();
    let files = graph_of(src);
    let found: Vec<String> = circles(&files).iter().map(|c| names(c)).collect();
    assert_eq!(found, vec!["x::a, x::b".to_string()]);
    assert!(circles(&folders(&files)).is_empty(), "y only uses x");
    // y::c → x::a, and now x::a → y::c: a circle between the folders too.
    std::fs::write(
        src.join("x/a.rs"),
        "use super::b::B;\nuse crate::y::c::f;\npub struct A;\n",
    )
    .unwrap();
    let files = graph_of(src);
    let folders_found: Vec<String> = circles(&folders(&files)).iter().map(|c| names(c)).collect();
    assert_eq!(folders_found, vec!["x, y".to_string()]);
}
