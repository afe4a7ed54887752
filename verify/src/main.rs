//! `verify`: runs the ipmc3d verification scenes and writes
//! `results/<scene>/report.json` with PNG plots beside it.
//!
//! Exit status: 0 when every check of every scene passes, 1 when a check
//! failed or a stage errored, 2 for bad input (a scene file that does not
//! parse or is out of range, or over the memory or work budget — nothing is
//! written for it), 130 when interrupted by SIGINT (Ctrl-C): the run stops
//! at the next safe point — between FD time steps, between the items of the
//! long loops, between stages ([`ipmc3d_verify::interrupt`]); the interrupted
//! scene writes no report (its previous report, if any, is kept untouched),
//! every finished scene's report is kept and listed, and no later scene
//! starts.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use ipmc3d_verify::interrupt;
use ipmc3d_verify::report::regime::summary_line;
use ipmc3d_verify::scene::outputs::list_entry;
use ipmc3d_verify::scene::resources::check_work;
use ipmc3d_verify::scene::{load_scene, run_scene, Scene};

extern "C" fn on_sigint(_: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    interrupt::request();
}

/// Routes SIGINT to [`interrupt::request`] instead of killing the process.
fn install_sigint() {
    let handler: extern "C" fn(libc::c_int) = on_sigint;
    // SAFETY: the handler only stores to an atomic, which is
    // async-signal-safe; `signal` is given a valid function pointer.
    unsafe {
        libc::signal(libc::SIGINT, handler as libc::sighandler_t);
    }
}

/// Verification harness for the closed-form 3D IPMC model of Annabestani et al.
///
/// Without arguments, runs every scene in verify/scenes/ (see
/// verify/scenes/README.md for the schema) and writes results/SCENE/.
#[derive(Parser, Debug)]
#[command(name = "verify", version, about, long_about = None)]
struct Cli {
    /// Run only this scene file (JSON).
    #[arg(long, value_name = "FILE")]
    scene: Option<PathBuf>,
    /// Output directory; each scene writes DIR/SCENE/ (report.json and PNGs).
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,
    /// List the scenes (name, file, stages, estimated memory and time per
    /// stage, the files each writes) and exit.
    #[arg(long)]
    list: bool,
    /// Worker threads for the parallel kernels (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Smoke run: apply each scene's "quick" patch (coarser grids, fewer harmonics).
    #[arg(long)]
    quick: bool,
    /// Lift the work budget (scenes predicted to take over an hour); the
    /// memory budget always applies.
    #[arg(long)]
    allow_long: bool,
    /// Directory of scene files used when --scene is not given.
    #[arg(long, value_name = "DIR", default_value = "verify/scenes")]
    scenes: PathBuf,
    /// Print the JSON Schema of scene files and exit (the committed copy is
    /// verify/scenes/scene.schema.json).
    #[arg(long)]
    print_schema: bool,
}

fn scene_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let rd = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: cannot list scenes: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| ipmc3d_verify::scene::json_schema::is_scene_file(p))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("{}: no *.json scene files", dir.display()));
    }
    Ok(files)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if cli.print_schema {
        print!("{}", ipmc3d_verify::scene::json_schema::scene_schema_text());
        return ExitCode::SUCCESS;
    }
    if let Err(e) = configure_threads(cli.threads) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let Some(scenes) = load_all(&cli) else {
        return ExitCode::from(2);
    };
    if cli.list {
        for (f, s) in &scenes {
            print!("{}", list_entry(f, s, &cli.out));
        }
        return ExitCode::SUCCESS;
    }
    install_sigint();
    let mut run = run_all(&scenes, &cli.out);
    print_summary(&mut run, &cli.out);
    if run.interrupted {
        eprintln!(
            "interrupted (SIGINT): kept {} finished scene report(s){}",
            run.totals.len(),
            run.totals
                .iter()
                .map(|(_, _, f)| format!("\n  {f}"))
                .collect::<String>()
        );
        return ExitCode::from(130);
    }
    if run.failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// `--threads N`: the global rayon pool (N ≥ 1).
fn configure_threads(threads: Option<usize>) -> Result<(), String> {
    let Some(n) = threads else {
        return Ok(());
    };
    if n == 0 {
        return Err("--threads 0: allowed 1 or more".into());
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global()
        .map_err(|e| format!("--threads {n}: {e}"))
}

/// Loads and validates every scene before running any (bad input writes
/// nothing): `None` after printing every refusal.
fn load_all(cli: &Cli) -> Option<Vec<(PathBuf, Scene)>> {
    let files = match &cli.scene {
        Some(f) => vec![f.clone()],
        None => match scene_files(&cli.scenes) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("error: {e}");
                return None;
            }
        },
    };
    let mut scenes: Vec<(PathBuf, Scene)> = Vec::new();
    let mut bad = false;
    for f in &files {
        match load_scene(f, cli.quick).and_then(|s| {
            if cli.allow_long {
                Ok(s)
            } else {
                check_work(f, &s).map(|()| s)
            }
        }) {
            Ok(s) => scenes.push((f.clone(), s)),
            Err(e) => {
                eprintln!("error: {e}");
                bad = true;
            }
        }
    }
    // Two scenes with one name would write into one results directory.
    for (i, (fa, a)) in scenes.iter().enumerate() {
        if let Some((fb, _)) = scenes[..i].iter().find(|(_, b)| b.name == a.name) {
            eprintln!(
                "error: {}: at `name`: {:?} is already the name of {}; scene names must be unique (they name results/<name>/)",
                fa.display(),
                a.name,
                fb.display()
            );
            bad = true;
        }
    }
    (!bad).then_some(scenes)
}

/// What the run of every scene left for the summary.
#[derive(Default)]
struct RunSummary {
    /// (scene, check) of every finished scene.
    rows: Vec<(String, ipmc3d_verify::report::Check)>,
    /// (scene, wall seconds, report file) of every finished scene.
    totals: Vec<(String, f64, String)>,
    /// The scenes' regime lines.
    validity_lines: Vec<String>,
    /// A check failed, a scene errored or the page could not be written.
    failed: bool,
    /// SIGINT stopped the run.
    interrupted: bool,
}

/// Runs the scenes in order, with a progress bar each, until done or interrupted.
fn run_all(scenes: &[(PathBuf, Scene)], out: &Path) -> RunSummary {
    let mut run = RunSummary::default();
    for (_, scene) in scenes {
        if interrupt::requested() {
            run.interrupted = true;
            break;
        }
        let bar = ProgressBar::with_draw_target(
            Some(scene.stages.len() as u64),
            ProgressDrawTarget::stderr(),
        );
        bar.set_style(
            ProgressStyle::with_template("{prefix:>16} [{bar:20}] {pos}/{len} {msg} ({elapsed})")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_prefix(scene.name.clone());
        bar.enable_steady_tick(Duration::from_millis(200));
        let t0 = Instant::now();
        let outcome = run_scene(scene, out, &|stage| {
            bar.set_message(stage.to_string());
            bar.inc(if bar.message().is_empty() { 0 } else { 1 });
        });
        bar.finish_and_clear();
        match outcome {
            Err(e) if interrupt::is_interrupt(&e) => {
                eprintln!(
                    "{}: {e}; no report written (a previous {} is kept untouched)",
                    scene.name,
                    out.join(&scene.name).join("report.json").display()
                );
                run.interrupted = true;
                break;
            }
            Ok(o) => {
                if !o.report.all_pass() {
                    run.failed = true;
                }
                run.validity_lines
                    .extend(summary_line(&scene.name, &o.report.validity));
                for e in &o.report.errors {
                    eprintln!("{}: stage {} failed: {}", scene.name, e.stage, e.message);
                }
                run.totals.push((
                    scene.name.clone(),
                    t0.elapsed().as_secs_f64(),
                    o.report_file.display().to_string(),
                ));
                for c in o.report.checks {
                    run.rows.push((scene.name.clone(), c));
                }
            }
            Err(e) => {
                eprintln!("{}: {e}", scene.name);
                run.failed = true;
            }
        }
    }
    run
}

/// The check table, the scene times, the results page and the counts.
fn print_summary(run: &mut RunSummary, out: &Path) {
    println!(
        "{:<18} {:<52} {:>12} {:>12} {:>5}",
        "scene", "check", "value", "limit", "pass"
    );
    for (scene, c) in &run.rows {
        let v = c.value.map_or("-".to_string(), |v| format!("{v:.4e}"));
        let l = c.limit.map_or("-".to_string(), |v| format!("{v:.1e}"));
        println!(
            "{:<18} {:<52} {:>12} {:>12} {:>5}",
            scene,
            truncate(&c.name, 52),
            v,
            l,
            if c.pass { "ok" } else { "FAIL" }
        );
    }
    println!();
    for (name, secs, file) in &run.totals {
        println!("{name:<18} {secs:>8.2} s  {file}");
    }
    let ran: Vec<String> = run.totals.iter().map(|t| t.0.clone()).collect();
    match ipmc3d_verify::report::html::write_index(out, &ran) {
        Ok(p) => println!("{}", p.display()),
        Err(e) => {
            eprintln!("error: {e}");
            run.failed = true;
        }
    }
    for line in &run.validity_lines {
        println!("{line}");
    }
    let fails = run.rows.iter().filter(|(_, c)| !c.pass).count();
    println!(
        "{} checks, {} passed, {} failed",
        run.rows.len(),
        run.rows.len() - fails,
        fails
    );
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        s.chars().take(n - 1).collect::<String>() + "…"
    }
}
