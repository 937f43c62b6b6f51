//! The layering the compiler cannot see: the engine's manifest names no terminal or
//! command-line crate, and no source file of either crate takes a name from a file that
//! takes one from it back, directly or through others (an import circle). A folder's `mod`
//! declarations and its `pub use` of its own children are not imports; a name reached
//! through a re-export counts as taken from the file that defines it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Crates the engine must not depend on: the terminal, the command line, progress bars and
/// the user's folders are the tutor's.
const TUTOR_ONLY: &[&str] = &["ratatui", "crossterm", "clap", "indicatif", "directories"];

#[test]
fn the_engine_manifest_has_no_terminal_or_command_line_dependency() {
    let manifest = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml")).unwrap();
    for name in TUTOR_ONLY {
        let named = manifest
            .lines()
            .map(str::trim_start)
            .any(|line| line.starts_with(&format!("{name} ")) || line.starts_with(&format!("{name}=")));
        assert!(!named, "the engine's Cargo.toml depends on `{name}`");
    }
}

#[test]
fn no_source_file_imports_in_a_circle() {
    let engine = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tree = Tree::read(&[
        ("rltutor_engine", engine.join("src")),
        ("rltutor", engine.join("../src")),
    ]);
    assert!(
        tree.files.len() > 100,
        "found only {} source files",
        tree.files.len()
    );
    let edges = tree.edges();
    let circles = strongly_connected(&edges);
    let report: Vec<String> = circles
        .iter()
        .map(|group| {
            let inside: BTreeSet<&Module> = group.iter().collect();
            let arrows: Vec<String> = group
                .iter()
                .flat_map(|a| {
                    edges[a]
                        .iter()
                        .filter(|b| inside.contains(b))
                        .map(move |b| format!("    {} -> {}", a.name(), b.name()))
                })
                .collect();
            format!("{} files:\n{}", group.len(), arrows.join("\n"))
        })
        .collect();
    assert!(
        circles.is_empty(),
        "{} import circles:\n{}",
        circles.len(),
        report.join("\n")
    );
}

/// A source file as a module: its crate and its path inside it (`["rl", "agents"]` for
/// `rl/agents/mod.rs`).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
struct Module {
    krate: &'static str,
    path: Vec<String>,
}

impl Module {
    fn name(&self) -> String {
        format!("{}::{}", self.krate, self.path.join("::"))
    }

    fn child(&self, name: &str) -> Module {
        let mut path = self.path.clone();
        path.push(name.to_string());
        Module {
            krate: self.krate,
            path,
        }
    }

    fn contains(&self, other: &Module) -> bool {
        self.krate == other.krate && other.path.len() > self.path.len() && other.path.starts_with(&self.path)
    }
}

/// One file's imports: each path it names, and whether it came from a `pub use`.
struct File {
    uses: Vec<(Vec<String>, bool)>,
    /// `pub use` re-exports: the name they give and the path they name.
    reexports: BTreeMap<String, Vec<String>>,
    /// `pub use PATH::*`.
    globs: Vec<Vec<String>>,
    /// Names the file itself defines (`fn`, `struct`, `mod`, `macro_rules!` ...).
    defines: BTreeSet<String>,
}

struct Tree {
    files: BTreeMap<Module, File>,
    crates: Vec<&'static str>,
}

impl Tree {
    fn read(crates: &[(&'static str, PathBuf)]) -> Self {
        let mut files = BTreeMap::new();
        for (krate, src) in crates {
            for path in rust_files(src) {
                let rel = path.strip_prefix(src).unwrap();
                let mut parts: Vec<String> = rel
                    .with_extension("")
                    .iter()
                    .map(|p| p.to_string_lossy().into_owned())
                    .collect();
                if parts == ["main"] {
                    continue; // the binary: a crate of its own that nothing imports from
                }
                if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
                    parts.pop();
                }
                let text = std::fs::read_to_string(&path).unwrap();
                files.insert(Module { krate, path: parts }, File::parse(&code_only(&text)));
            }
        }
        Tree {
            files,
            crates: crates.iter().map(|(k, _)| *k).collect(),
        }
    }

    /// Which file `path`, named in `from`, takes its name from.
    fn resolve(&self, from: &Module, path: &[String], depth: usize) -> Option<Module> {
        let first = path.first()?;
        let (mut base, rest) = match first.as_str() {
            "crate" => (
                Module {
                    krate: from.krate,
                    path: vec![],
                },
                &path[1..],
            ),
            "self" => (from.clone(), &path[1..]),
            "super" => {
                let supers = path.iter().take_while(|s| *s == "super").count();
                let mut m = from.clone();
                m.path.truncate(m.path.len().saturating_sub(supers));
                (m, &path[supers..])
            }
            name if self.files.contains_key(&from.child(name)) => (from.clone(), path),
            name => {
                let krate = *self.crates.iter().find(|k| **k == name)?;
                (Module { krate, path: vec![] }, &path[1..])
            }
        };
        if depth > 16 {
            return None;
        }
        let mut rest = rest;
        while let Some((head, tail)) = rest.split_first() {
            let next = base.child(head);
            if !self.files.contains_key(&next) {
                break;
            }
            base = next;
            rest = tail;
        }
        let file = self.files.get(&base)?;
        // A name the file only re-exports is taken from where it points.
        if let Some((name, tail)) = rest.split_first()
            && !file.defines.contains(name)
        {
            if let Some(target) = file.reexports.get(name) {
                let through: Vec<String> = target.iter().chain(tail).cloned().collect();
                if let Some(found) = self.resolve(&base, &through, depth + 1) {
                    return Some(found);
                }
            }
            for glob in &file.globs {
                let through: Vec<String> = glob.iter().chain(rest).cloned().collect();
                if let Some(found) = self.resolve(&base, &through, depth + 1)
                    && found != base
                    && self.files[&found].defines.contains(name)
                {
                    return Some(found);
                }
            }
        }
        Some(base)
    }

    fn edges(&self) -> BTreeMap<Module, BTreeSet<Module>> {
        let mut edges: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
        for (module, file) in &self.files {
            let out = edges.entry(module.clone()).or_default();
            for (path, is_pub) in &file.uses {
                let Some(target) = self.resolve(module, path, 0) else {
                    continue;
                };
                if target == *module || (*is_pub && module.contains(&target)) {
                    continue;
                }
                out.insert(target);
            }
        }
        edges
    }
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out
}

/// The source with comments, strings and character literals blanked out.
fn code_only(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c == 'r' && matches!(next, Some('#' | '"')) && !ident_before(&chars, i) {
            let hashes = chars[i + 1..].iter().take_while(|c| **c == '#').count();
            if chars.get(i + 1 + hashes) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            i += 2 + hashes;
            while i < chars.len()
                && !(chars[i] == '"'
                    && chars[i + 1..].iter().take(hashes).filter(|c| **c == '#').count() == hashes)
            {
                i += 1;
            }
            i += 1 + hashes;
            out.push_str("\"\"");
        } else if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' && (next == Some('\\') || chars.get(i + 2) == Some(&'\'')) {
            // A character literal ('x', '\n', '\u{..}'), not a lifetime.
            i += 1;
            while i < chars.len() && chars[i] != '\'' {
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("' '");
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn ident_before(chars: &[char], i: usize) -> bool {
    i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_')
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

impl File {
    fn parse(code: &str) -> File {
        let mut file = File {
            uses: Vec::new(),
            reexports: BTreeMap::new(),
            globs: Vec::new(),
            defines: BTreeSet::new(),
        };
        let words: Vec<&str> = code
            .split(|c: char| !is_ident(c) && c != '!')
            .filter(|w| !w.is_empty())
            .collect();
        for pair in words.windows(2) {
            if matches!(
                pair[0],
                "fn" | "struct"
                    | "enum"
                    | "trait"
                    | "type"
                    | "const"
                    | "static"
                    | "mod"
                    | "union"
                    | "macro_rules!"
            ) {
                file.defines.insert(pair[1].trim_end_matches('!').to_string());
            }
        }
        let depth = inline_module_depth(code);
        // `use` statements, blanked out of `rest` once read.
        let bytes = code.as_bytes();
        let mut rest = code.to_string();
        let mut at = 0;
        while let Some(found) = code[at..].find("use ") {
            let start = at + found;
            at = start + 4;
            if start > 0 && is_ident(bytes[start - 1] as char) {
                continue;
            }
            let Some(end) = code[at..].find(';') else { break };
            rest.replace_range(start..at + end, &" ".repeat(at + end - start));
            let tree: String = code[at..at + end]
                .chars()
                .filter(|c| !c.is_whitespace() || *c == ' ')
                .collect();
            let before = code[..start].trim_end();
            let is_pub = before.ends_with("pub")
                || (before.ends_with(')')
                    && before.rfind("pub(").is_some_and(|p| !before[p..].contains('\n')));
            for (path, alias) in expand(&tree) {
                // `self` inside a tree was expanded away; a leading one names this module.
                let mut segments: Vec<String> = path
                    .split("::")
                    .filter(|s| !(s.is_empty() || *s == "self"))
                    .map(str::to_string)
                    .collect();
                if path.starts_with("self::") || path == "self" {
                    segments.insert(0, "self".to_string());
                }
                if segments.last().is_some_and(|s| s == "*") {
                    segments.pop();
                    if is_pub {
                        file.globs.push(segments.clone());
                    }
                } else if is_pub {
                    let name = alias.clone().or_else(|| segments.last().cloned());
                    if let Some(name) = name {
                        file.reexports.insert(name, segments.clone());
                    }
                }
                if let Some(segments) = out_of_inline_modules(segments, depth[start]) {
                    file.uses.push((segments, is_pub));
                }
            }
            at += end;
        }
        // Paths written out in the code (`crate::rl::envs::make(...)`, `dqn::DqnAgent`).
        let chars: Vec<char> = rest.chars().collect();
        let byte_of: Vec<usize> = rest.char_indices().map(|(b, _)| b).collect();
        let mut i = 0;
        while i < chars.len() {
            if is_ident(chars[i]) && !ident_before(&chars, i) && !(i >= 1 && chars[i - 1] == ':') {
                let mut segments = Vec::new();
                let mut j = i;
                loop {
                    let s = j;
                    while j < chars.len() && is_ident(chars[j]) {
                        j += 1;
                    }
                    segments.push(chars[s..j].iter().collect::<String>());
                    if chars.get(j) == Some(&':')
                        && chars.get(j + 1) == Some(&':')
                        && chars.get(j + 2).is_some_and(|c| is_ident(*c))
                    {
                        j += 2;
                    } else {
                        break;
                    }
                }
                if segments.len() > 1
                    && let Some(segments) = out_of_inline_modules(segments, depth[byte_of[i]])
                {
                    file.uses.push((segments, false));
                }
                i = j.max(i + 1);
            } else {
                i += 1;
            }
        }
        file
    }
}

/// For every byte of `code`, how many inline modules (`mod tests { … }`) it is inside.
fn inline_module_depth(code: &str) -> Vec<usize> {
    let bytes = code.as_bytes();
    let mut depth = vec![0; bytes.len() + 1];
    let mut at = 0;
    while let Some(found) = code[at..].find("mod ") {
        let start = at + found;
        at = start + 4;
        if start > 0 && is_ident(bytes[start - 1] as char) {
            continue;
        }
        let after = code[at..].trim_start();
        let name_len = after.find(|c: char| !is_ident(c)).unwrap_or(after.len());
        let Some(open) = after[name_len..].trim_start().strip_prefix('{') else {
            continue;
        };
        let body = code.len() - open.len();
        let mut level = 1;
        let mut end = body;
        for (i, b) in bytes[body..].iter().enumerate() {
            match b {
                b'{' => level += 1,
                b'}' => level -= 1,
                _ => {}
            }
            if level == 0 {
                end = body + i;
                break;
            }
        }
        for d in &mut depth[body..end] {
            *d += 1;
        }
    }
    depth
}

/// A path written `depth` inline modules deep, as seen from the file: `None` when it names
/// the file itself (`super::*` in a file's `mod tests`), else with the inner `super`s gone.
fn out_of_inline_modules(segments: Vec<String>, depth: usize) -> Option<Vec<String>> {
    if depth == 0 {
        return Some(segments);
    }
    match segments.first().map(String::as_str) {
        Some("self") => None,
        Some("super") => {
            let supers = segments.iter().take_while(|s| *s == "super").count();
            (supers > depth).then(|| segments[depth..].to_vec())
        }
        _ => Some(segments),
    }
}

/// The paths of a use tree (`a::{b, c::{d as e}}`), each with its alias.
fn expand(tree: &str) -> Vec<(String, Option<String>)> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        return match tree.split_once(" as ") {
            Some((path, alias)) => vec![(path.replace(' ', ""), Some(alias.trim().to_string()))],
            None => vec![(tree.replace(' ', ""), None)],
        };
    };
    let prefix = tree[..open].replace(' ', "");
    let body = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let mut parts = Vec::new();
    let (mut depth, mut current) = (0, String::new());
    for c in body.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if c == ',' && depth == 0 {
            parts.push(std::mem::take(&mut current));
        } else {
            current.push(c);
        }
    }
    parts.push(current);
    parts
        .iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(|p| expand(p))
        .map(|(path, alias)| {
            let joined = if path == "self" {
                prefix.trim_end_matches("::").to_string()
            } else {
                format!("{prefix}{path}")
            };
            (joined, alias)
        })
        .collect()
}

/// The groups of two or more files that reach each other (Tarjan's algorithm).
fn strongly_connected(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<Module>> {
    struct Search<'a> {
        edges: &'a BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<&'a Module, usize>,
        low: BTreeMap<&'a Module, usize>,
        stack: Vec<&'a Module>,
        on_stack: BTreeSet<&'a Module>,
        groups: Vec<Vec<Module>>,
    }
    impl<'a> Search<'a> {
        fn visit(&mut self, v: &'a Module) {
            let n = self.index.len();
            self.index.insert(v, n);
            self.low.insert(v, n);
            self.stack.push(v);
            self.on_stack.insert(v);
            for w in self.edges.get(v).into_iter().flatten() {
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let low = self.low[v].min(self.low[w]);
                    self.low.insert(v, low);
                } else if self.on_stack.contains(w) {
                    let low = self.low[v].min(self.index[w]);
                    self.low.insert(v, low);
                }
            }
            if self.low[v] == self.index[v] {
                let mut group = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(w);
                    group.push(w.clone());
                    if w == v {
                        break;
                    }
                }
                if group.len() > 1 {
                    group.sort();
                    self.groups.push(group);
                }
            }
        }
    }
    let mut search = Search {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        groups: Vec::new(),
    };
    for v in edges.keys() {
        if !search.index.contains_key(v) {
            search.visit(v);
        }
    }
    search.groups
}
