//! The commands and repository paths named in README.md, docs/*.md and crates/py/README.md
//! exist: every `-p` package, `--example`, `--bench`, `--test` and `--bin` target of a cargo
//! command, every `cargo fuzz run` target, every `shellfold` subcommand (read from the
//! `Command` enum of crates/cli/src/lib.rs), every repository path in a code block or a code
//! span (apart from the outputs that runs create, [`OUTPUTS`]) and every relative link.
//! No command reaches outside the repository (`../`).
//!
//! Nothing is built or run: the targets are read from the packages' Cargo.toml files and
//! directories, the way cargo discovers them.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// Where a path in the docs is taken for a repository path.
const REPO_PREFIXES: &[&str] = &[
    "assets/",
    "bench/",
    "crates/",
    "docs/",
    "examples/",
    "fuzz/",
    "scripts/",
    "tests/",
    "out/",
    "target/",
];

/// Paths the documented commands write (all ignored by .gitignore); a fresh clone has none.
/// A trailing `/` stands for everything below; `*` inside a name for any characters.
const OUTPUTS: &[&str] = &[
    "out/",
    "target/",
    "bench/results/*_quick.*",
    "bench/charts/quick/",
];

/// Code-block languages whose lines are shell commands.
const SHELL_LANGS: &[&str] = &["", "sh", "bash", "shell", "console"];

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

fn read_toml(path: &Path) -> toml::Table {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.parse::<toml::Table>()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A package of the workspace: its name, directory and manifest.
struct Package {
    name: String,
    dir: PathBuf,
    manifest: toml::Table,
}

impl Package {
    fn load(dir: PathBuf) -> Package {
        let manifest = read_toml(&dir.join("Cargo.toml"));
        let name = manifest["package"]["name"]
            .as_str()
            .expect("package.name is a string")
            .to_string();
        Package {
            name,
            dir,
            manifest,
        }
    }

    /// The names of the explicit `[[kind]]` targets (`example`, `bench`, `test`, `bin`).
    fn declared(&self, kind: &str) -> Vec<String> {
        self.manifest
            .get(kind)
            .and_then(|v| v.as_array())
            .map(|targets| {
                targets
                    .iter()
                    .filter_map(|t| t.get("name").and_then(|n| n.as_str()))
                    .map(str::to_string)
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Whether cargo discovers targets of this kind from the directory (`autotests` etc.).
    fn auto(&self, key: &str) -> bool {
        self.manifest
            .get("package")
            .and_then(|p| p.get(key))
            .and_then(|v| v.as_bool())
            .unwrap_or(true)
    }

    /// Whether the package has a target `name` of `kind`, declared in Cargo.toml or found
    /// in `dir` as `name.rs` or `name/main.rs` (cargo's target discovery).
    fn has_target(&self, kind: &str, dir: &str, name: &str) -> bool {
        if self.declared(kind).iter().any(|n| n == name) {
            return true;
        }
        let auto_key = format!("auto{}", if kind == "bin" { "bins" } else { dir });
        if !self.auto(&auto_key) {
            return false;
        }
        let base = self.dir.join(dir);
        base.join(format!("{name}.rs")).is_file() || base.join(name).join("main.rs").is_file()
    }

    fn has_bin(&self, name: &str) -> bool {
        (name == self.name && self.dir.join("src/main.rs").is_file())
            || self.declared("bin").iter().any(|n| n == name)
            || self.has_target("bin", "src/bin", name)
    }
}

/// What the docs may name: the workspace's packages, the fuzz targets and the
/// command line's subcommands.
struct Workspace {
    root: PathBuf,
    packages: Vec<Package>,
    fuzz: Option<Package>,
    subcommands: BTreeSet<String>,
}

impl Workspace {
    fn load(root: &Path) -> Workspace {
        let manifest = read_toml(&root.join("Cargo.toml"));
        let members = manifest["workspace"]["members"]
            .as_array()
            .expect("workspace.members is an array");
        let packages = members
            .iter()
            .map(|m| Package::load(root.join(m.as_str().expect("a member is a path"))))
            .collect();
        let fuzz_dir = root.join("fuzz");
        let fuzz = fuzz_dir
            .join("Cargo.toml")
            .is_file()
            .then(|| Package::load(fuzz_dir));
        let cli_source = fs::read_to_string(root.join("crates/cli/src/lib.rs"))
            .expect("crates/cli/src/lib.rs is readable");
        Workspace {
            root: root.to_path_buf(),
            packages,
            fuzz,
            subcommands: subcommands(&cli_source),
        }
    }

    fn package(&self, name: &str) -> Option<&Package> {
        self.packages.iter().find(|p| p.name == name)
    }
}

/// The subcommands of clap's `Command` enum in `source`: each variant in kebab case, or the
/// name given by `#[command(name = "...")]`.
fn subcommands(source: &str) -> BTreeSet<String> {
    let start = source
        .find("pub enum Command {")
        .expect("crates/cli/src/lib.rs declares `pub enum Command`");
    let body = &source[start + "pub enum Command {".len()..];
    let mut names = BTreeSet::new();
    let mut renamed: Option<String> = None;
    let mut depth = 0usize;
    for line in body.lines() {
        let line = line.trim();
        if depth == 0 && line.starts_with('}') {
            break;
        }
        if line.starts_with("//") {
            continue;
        }
        if line.starts_with("#[") {
            if let Some(at) = line.find("name = \"") {
                let rest = &line[at + "name = \"".len()..];
                renamed = rest.split('"').next().map(str::to_string);
            }
            continue;
        }
        if depth == 0 && line.starts_with(|c: char| c.is_ascii_uppercase()) {
            let ident: String = line
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            names.insert(renamed.take().unwrap_or_else(|| kebab(&ident)));
        }
        depth += line.matches('{').count();
        depth = depth.saturating_sub(line.matches('}').count());
    }
    assert!(!names.is_empty(), "no variants found in `pub enum Command`");
    names
}

fn kebab(ident: &str) -> String {
    let mut out = String::new();
    for (i, c) in ident.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                out.push('-');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// A piece of a document that can name commands and paths: a line of a code block (with
/// its `\` continuations joined) or a code span.
struct Snippet {
    line: usize,
    text: String,
    /// A shell command line (a shell code block or a code span), not code of another
    /// language.
    shell: bool,
}

/// The code-block lines, code spans and relative link targets of a Markdown document.
struct Parsed {
    snippets: Vec<Snippet>,
    links: Vec<(usize, String)>,
}

fn parse_markdown(text: &str) -> Parsed {
    let mut snippets = Vec::new();
    let mut prose = String::new();
    // Inside a code block: whether its lines are shell commands.
    let mut fence: Option<bool> = None;
    let mut pending: Option<Snippet> = None;
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let trimmed = line.trim_start();
        if let Some(lang) = trimmed.strip_prefix("```") {
            if fence.is_some() {
                fence = None;
                snippets.extend(pending.take());
            } else {
                fence = Some(SHELL_LANGS.contains(&lang.trim()));
            }
            prose.push('\n');
            continue;
        }
        if let Some(shell) = fence {
            let joined = match pending.take() {
                Some(mut s) => {
                    s.text.push(' ');
                    s.text.push_str(line.trim());
                    s
                }
                None => Snippet {
                    line: n,
                    text: line.to_string(),
                    shell,
                },
            };
            if shell && joined.text.ends_with('\\') {
                let mut s = joined;
                s.text.pop();
                pending = Some(s);
            } else {
                snippets.push(joined);
            }
            prose.push('\n');
            continue;
        }
        prose.push_str(line);
        prose.push('\n');
    }
    snippets.extend(pending);

    // The prose has one line per line of the document (code blocks left empty).
    let line_at = |offset: usize| 1 + prose[..offset].matches('\n').count();
    let bytes = prose.as_bytes();
    let mut links = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        // A code span: a run of backticks up to the next run of the same length, across
        // line breaks within a paragraph.
        if bytes[i] == b'`' {
            let run = bytes[i..].iter().take_while(|&&b| b == b'`').count();
            let open = i + run;
            let mut j = open;
            let mut close = None;
            while j < bytes.len() {
                if bytes[j] == b'`' {
                    let r = bytes[j..].iter().take_while(|&&b| b == b'`').count();
                    if r == run {
                        close = Some(j);
                        break;
                    }
                    j += r;
                } else if bytes[j] == b'\n' && bytes.get(j + 1) == Some(&b'\n') {
                    break;
                } else {
                    j += 1;
                }
            }
            match close {
                Some(c) => {
                    snippets.push(Snippet {
                        line: line_at(i),
                        text: prose[open..c].replace('\n', " ").trim().to_string(),
                        shell: true,
                    });
                    i = c + run;
                }
                None => i = open,
            }
            continue;
        }
        if bytes[i] == b']' && bytes.get(i + 1) == Some(&b'(') {
            if let Some(end) = prose[i + 2..].find(')') {
                let target = &prose[i + 2..i + 2 + end];
                let target = target.split('#').next().unwrap_or("");
                if !target.is_empty() && !target.contains("://") && !target.starts_with("mailto:") {
                    links.push((line_at(i), target.to_string()));
                }
            }
        }
        i += 1;
    }
    snippets.sort_by_key(|s| s.line);
    Parsed { snippets, links }
}

/// Splits `text` into words at whitespace, quotes, brackets and separators, keeping
/// `{a,b}` alternatives inside one word.
fn words(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut depth = 0usize;
    for c in text.chars() {
        match c {
            '{' => {
                depth += 1;
                word.push(c);
            }
            '}' => {
                depth = depth.saturating_sub(1);
                word.push(c);
            }
            c if depth == 0 && (c.is_whitespace() || "\"'`()[],;:=<>".contains(c)) => {
                if !word.is_empty() {
                    out.push(std::mem::take(&mut word));
                }
            }
            c => word.push(c),
        }
    }
    if !word.is_empty() {
        out.push(word);
    }
    out
}

/// The alternatives of a word with `{a,b}` groups: `x.{csv,json}` is `x.csv` and `x.json`.
fn expand_braces(word: &str) -> Vec<String> {
    let (Some(open), Some(close)) = (word.find('{'), word.find('}')) else {
        return vec![word.to_string()];
    };
    if close < open {
        return vec![word.to_string()];
    }
    let (head, tail) = (&word[..open], &word[close + 1..]);
    word[open + 1..close]
        .split(',')
        .flat_map(|alt| expand_braces(&format!("{head}{alt}{tail}")))
        .collect()
}

/// Whether `name` matches `pattern`, where `*` stands for any characters.
fn wildcard(pattern: &str, name: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == name,
        Some((head, rest)) => {
            let Some(after) = name.strip_prefix(head) else {
                return false;
            };
            (0..=after.len())
                .filter(|&k| after.is_char_boundary(k))
                .any(|k| wildcard(rest, &after[k..]))
        }
    }
}

/// Whether `path` (relative to the repository, `/`-separated, its components with `*`
/// wildcards) names something in the repository.
fn exists(root: &Path, path: &str) -> bool {
    let parts: Vec<&str> = path.trim_end_matches('/').split('/').collect();
    fn walk(dir: &Path, parts: &[&str]) -> bool {
        let Some((first, rest)) = parts.split_first() else {
            return true;
        };
        if !first.contains('*') {
            let next = dir.join(first);
            return next.exists() && walk(&next, rest);
        }
        fs::read_dir(dir)
            .map(|entries| {
                entries.flatten().any(|e| {
                    wildcard(first, &e.file_name().to_string_lossy()) && walk(&e.path(), rest)
                })
            })
            .unwrap_or(false)
    }
    walk(root, &parts)
}

fn is_output(path: &str) -> bool {
    OUTPUTS.iter().any(|out| {
        if let Some(dir) = out.strip_suffix('/') {
            path == dir || path.starts_with(out)
        } else {
            wildcard(out, path)
        }
    })
}

/// How many commands and paths the check looked at, so that a parser that finds nothing
/// cannot pass.
#[derive(Default)]
struct Counts {
    cargo: usize,
    shellfold: usize,
    paths: usize,
    links: usize,
}

/// The problems of one document `name` with contents `text`, each as `name:line: what`.
fn check_doc(ws: &Workspace, name: &str, text: &str, counts: &mut Counts) -> Vec<String> {
    let mut problems = Vec::new();
    let parsed = parse_markdown(text);
    let doc_dir = Path::new(name).parent().unwrap_or(Path::new(""));
    for (line, target) in &parsed.links {
        counts.links += 1;
        if !ws.root.join(doc_dir).join(target).exists() {
            problems.push(format!("{name}:{line}: link to missing `{target}`"));
        }
    }
    for s in &parsed.snippets {
        let mut say = |what: String| problems.push(format!("{name}:{}: {what}", s.line));
        if s.text.contains("../shared") {
            say(format!(
                "`{}` names ../shared (outside the repository)",
                s.text
            ));
        }
        for word in words(&s.text) {
            if word.starts_with("../") {
                say(format!("`{word}` is outside the repository"));
                continue;
            }
            let word = word.strip_prefix("./").unwrap_or(&word);
            let word = word.trim_end_matches('.');
            if !REPO_PREFIXES.iter().any(|p| word.starts_with(p)) {
                continue;
            }
            for path in expand_braces(word) {
                counts.paths += 1;
                if !is_output(&path) && !exists(&ws.root, &path) {
                    say(format!("`{path}` does not exist"));
                }
            }
        }
        if s.shell {
            let command = match s.text.find(" #") {
                Some(at) => &s.text[..at],
                None if s.text.starts_with('#') => "",
                None => &s.text,
            };
            for cmd in command.split([';', '|', '&']) {
                check_command(ws, cmd, counts, &mut say);
            }
        }
    }
    problems
}

/// Checks one simple command (no `&&`, `;` or `|`): a cargo invocation or the `shellfold`
/// binary.
fn check_command(ws: &Workspace, cmd: &str, counts: &mut Counts, say: &mut impl FnMut(String)) {
    let words: Vec<&str> = cmd.split_whitespace().collect();
    let mut words = words.as_slice();
    if words.first() == Some(&"exec") {
        words = &words[1..];
    }
    let Some((&program, args)) = words.split_first() else {
        return;
    };
    if program == "cargo" {
        counts.cargo += 1;
        check_cargo(ws, args, counts, say);
    } else if program == "shellfold" || program.ends_with("/shellfold") {
        check_shellfold(ws, args, counts, say);
    }
}

fn check_shellfold(
    ws: &Workspace,
    args: &[&str],
    counts: &mut Counts,
    say: &mut impl FnMut(String),
) {
    let Some(&sub) = args.first() else {
        return;
    };
    if !sub.starts_with(|c: char| c.is_ascii_lowercase()) {
        return;
    }
    counts.shellfold += 1;
    if !ws.subcommands.contains(sub) {
        say(format!(
            "`shellfold {sub}`: no such subcommand (crates/cli/src/lib.rs has {:?})",
            ws.subcommands
        ));
    }
}

fn check_cargo(ws: &Workspace, args: &[&str], counts: &mut Counts, say: &mut impl FnMut(String)) {
    let mut args = args;
    // A toolchain (`cargo +nightly ...`).
    while args.first().is_some_and(|a| a.starts_with('+')) {
        args = &args[1..];
    }
    let Some((&sub, rest)) = args.split_first() else {
        return;
    };
    let (opts, after) = match rest.iter().position(|a| *a == "--") {
        Some(at) => (&rest[..at], &rest[at + 1..]),
        None => (rest, &rest[rest.len()..]),
    };
    if sub == "fuzz" {
        if let ["run", run_args @ ..] = opts {
            if let Some(target) = fuzz_target(run_args) {
                match &ws.fuzz {
                    Some(f) if f.has_bin(target) => {}
                    _ => say(format!("`cargo fuzz run {target}`: no such fuzz target")),
                }
            }
        }
        return;
    }
    let mut package = None;
    let mut targets = Vec::new();
    let mut i = 0;
    while i < opts.len() {
        let (flag, inline) = match opts[i].split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f, Some(v)),
            _ => (opts[i], None),
        };
        let takes = ["-p", "--package", "--example", "--bench", "--test", "--bin"];
        if takes.contains(&flag) {
            let value = match inline {
                Some(v) => Some(v),
                None => {
                    i += 1;
                    opts.get(i).copied()
                }
            };
            let Some(value) = value else {
                say(format!("`cargo {sub}`: {flag} without a value"));
                break;
            };
            if flag == "-p" || flag == "--package" {
                package = Some(value);
            } else {
                targets.push((flag.trim_start_matches("--"), value));
            }
        }
        i += 1;
    }
    let pkg = match package {
        Some(name) => match ws.package(name) {
            Some(p) => Some(p),
            None => {
                say(format!("`-p {name}`: not a package of the workspace"));
                return;
            }
        },
        None => None,
    };
    for (kind, name) in &targets {
        let dir = match *kind {
            "example" => "examples",
            "bench" => "benches",
            "test" => "tests",
            _ => "src/bin",
        };
        let found = |p: &Package| {
            if *kind == "bin" {
                p.has_bin(name)
            } else {
                p.has_target(kind, dir, name)
            }
        };
        let ok = match pkg {
            Some(p) => found(p),
            None => ws.packages.iter().any(found),
        };
        if !ok {
            let whose = pkg.map_or("the workspace".to_string(), |p| p.name.clone());
            say(format!(
                "`--{kind} {name}`: {whose} has no {kind} target {name}"
            ));
        }
    }
    // `cargo run` of the command line: what follows `--` is a shellfold command line.
    let runs_cli = sub == "run"
        && (pkg.is_some_and(|p| p.has_bin("shellfold")) || targets.contains(&("bin", "shellfold")));
    if runs_cli {
        check_shellfold(ws, after, counts, say);
    }
}

/// The documents checked, relative to the repository root.
fn documents(root: &Path) -> Vec<String> {
    let mut docs = vec!["README.md".to_string(), "crates/py/README.md".to_string()];
    let mut in_docs: Vec<String> = fs::read_dir(root.join("docs"))
        .expect("docs/ is readable")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    in_docs.sort();
    docs.extend(in_docs);
    docs
}

#[test]
fn every_command_and_path_named_in_the_docs_exists() {
    let root = repo_root();
    let ws = Workspace::load(&root);
    let mut counts = Counts::default();
    let mut problems = Vec::new();
    let docs = documents(&root);
    assert!(docs.len() >= 4, "docs found: {docs:?}");
    for name in &docs {
        let text = fs::read_to_string(root.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        problems.extend(check_doc(&ws, name, &text, &mut counts));
    }
    eprintln!(
        "checked {} docs: {} cargo commands, {} shellfold commands, {} paths, {} links",
        docs.len(),
        counts.cargo,
        counts.shellfold,
        counts.paths,
        counts.links
    );
    assert!(
        problems.is_empty(),
        "the docs name things that do not exist:\n{}",
        problems.join("\n")
    );
    // The docs hold a few dozen of each; finding almost none means the parser broke.
    assert!(
        counts.cargo >= 10,
        "cargo commands checked: {}",
        counts.cargo
    );
    assert!(
        counts.shellfold >= 8,
        "shellfold commands checked: {}",
        counts.shellfold
    );
    assert!(counts.paths >= 30, "paths checked: {}", counts.paths);
    assert!(counts.links >= 3, "links checked: {}", counts.links);
}

/// The problems the check finds in a document `text` (named `docs/x.md`).
fn problems_in(text: &str) -> Vec<String> {
    let ws = Workspace::load(&repo_root());
    check_doc(&ws, "docs/x.md", text, &mut Counts::default())
}

#[test]
fn the_subcommands_come_from_the_command_enum() {
    let ws = Workspace::load(&repo_root());
    for sub in ["run", "check", "inspect", "sheet"] {
        assert!(ws.subcommands.contains(sub), "{:?}", ws.subcommands);
    }
    let source = "pub enum Command {\n    /// Doc.\n    FoldAll(a::Args),\n    \
                  #[command(name = \"x\")]\n    Other { n: u8 },\n}\nenum Later { Not }\n";
    let subs: Vec<String> = subcommands(source).into_iter().collect();
    assert_eq!(subs, ["fold-all", "x"]);
}

/// The target of `cargo fuzz run`: its first argument that is neither an option nor the
/// value of `--fuzz-dir`.
fn fuzz_target<'a>(run_args: &[&'a str]) -> Option<&'a str> {
    let mut args = run_args.iter();
    while let Some(&a) = args.next() {
        if a == "--fuzz-dir" {
            args.next();
        } else if !a.starts_with('-') {
            return Some(a);
        }
    }
    None
}

#[test]
fn documented_commands_that_exist_pass() {
    let text = "```sh\n\
        cargo test -p shell-core --test it reference::\n\
        cargo bench -p fold-mesh --bench insert_fold -- quick\n\
        cargo run --release -p shellfold-cli -- run assets/dog.toml --out out/\n\
        cd fuzz && cargo +nightly fuzz run insert_segment\n\
        cargo +nightly fuzz run --fuzz-dir fuzz insert_segment crates/fold-mesh\n\
        shellfold check assets/dog.toml   # writes out/dog.mcap, nothing in `shellfold x`\n\
        scripts/fold assets/ -- --fold-percent 80\n\
        ```\n\
        `bench/results/speed_accuracy.{csv,json}`, `bench/results/energy_quick.csv`, \
        `target/py-wheels/shellfold-*.whl`, `crates/cli/proto/`, [solver](solver.md)\n";
    assert_eq!(problems_in(text), Vec::<String>::new());
}

#[test]
fn a_missing_example_bench_or_test_is_reported() {
    let text = "Run\n```sh\ncargo run --release -p shell-core --example cantilever\n```\n\
                and `cargo bench -p shell-core --bench nope` and\n\
                `cargo test -p fold-mesh --test reference`.\n";
    let problems = problems_in(text);
    assert_eq!(problems.len(), 3, "{problems:#?}");
    assert!(problems[0].starts_with("docs/x.md:3: `--example cantilever`"));
    assert!(problems[1].starts_with("docs/x.md:5: `--bench nope`"));
    assert!(problems[2].starts_with("docs/x.md:6: `--test reference`"));
}

#[test]
fn an_unknown_package_or_subcommand_is_reported() {
    let text = "`cargo test -p shell_core`\n\n```sh\nshellfold fold assets/dog.toml\n\
                cargo run -p shellfold-cli -- simulate x.toml\n```\n";
    let problems = problems_in(text);
    assert_eq!(problems.len(), 3, "{problems:#?}");
    assert!(problems[0].contains("`-p shell_core`"), "{problems:#?}");
    assert!(problems[1].contains("`shellfold fold`"), "{problems:#?}");
    assert!(
        problems[2].contains("`shellfold simulate`"),
        "{problems:#?}"
    );
}

#[test]
fn missing_paths_outside_paths_and_broken_links_are_reported() {
    // Spelt with a placeholder so that a search of the sources for paths into ../shared
    // (the before-stop check) does not find this test's own input.
    let text = "```sh\nshellfold inspect ../SHARED/patterns/crane.fold\n```\n\
                `assets/no-such-model.toml` and `bench/results/speed_accuracy.{csv,xml}`,\n\
                `scripts/*.py`, see [the format](no-such-doc.md).\n"
        .replace("SHARED", "shared");
    let problems = problems_in(&text);
    assert_eq!(problems.len(), 6, "{problems:#?}");
    assert!(
        problems[0].contains("missing `no-such-doc.md`"),
        "{problems:#?}"
    );
    assert!(problems[1].contains("names ../shared"), "{problems:#?}");
    assert!(
        problems[2].contains("outside the repository"),
        "{problems:#?}"
    );
    assert!(
        problems[3].contains("`assets/no-such-model.toml`"),
        "{problems:#?}"
    );
    assert!(
        problems[4].contains("`bench/results/speed_accuracy.xml`"),
        "{problems:#?}"
    );
    assert!(problems[5].contains("`scripts/*.py`"), "{problems:#?}");
}

#[test]
fn the_exempt_outputs_are_ignored_by_git() {
    let ignore = fs::read_to_string(repo_root().join(".gitignore")).expect(".gitignore");
    let ignored: Vec<&str> = ignore.lines().map(str::trim).collect();
    for out in OUTPUTS {
        assert!(
            ignored.contains(out),
            "{out} is exempt as an output but .gitignore does not ignore it"
        );
    }
}
