//! The plots need no system font library: no fontconfig/freetype crate may
//! be in the normal dependency tree (plotters' default features pull them
//! in; a fresh machine without the C libraries would fail to build).

const FORBIDDEN: [&str; 5] = [
    "fontconfig",
    "freetype",
    "servo-fontconfig",
    "yeslogic-fontconfig",
    "font-kit",
];

#[test]
fn plot_deps_no_system_font_crates() {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["tree", "--prefix", "none", "-e", "normal", "--offline"])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output();
    // A dependency check that cannot run is a failure, not a skip: it would
    // otherwise pass exactly when it checks nothing.
    let out = match out {
        Ok(o) if o.status.success() => o,
        Ok(o) => panic!(
            "`cargo tree` failed: {}",
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(e) => panic!("cannot run cargo: {e}"),
    };

    let tree = String::from_utf8_lossy(&out.stdout);
    // The tree must at least list plotters, or the check proves nothing.
    assert!(
        tree.lines().any(|l| l.starts_with("plotters ")),
        "unexpected cargo tree output:\n{tree}"
    );
    let bad: Vec<&str> = tree
        .lines()
        .filter(|l| {
            FORBIDDEN
                .iter()
                .any(|f| l.starts_with(&format!("{f} ")) || l.starts_with(&format!("{f}-sys ")))
        })
        .collect();
    assert!(
        bad.is_empty(),
        "system font crates in the dependency tree: {bad:?}"
    );
}
