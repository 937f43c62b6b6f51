//! `rltutor compare` and `rltutor sweep` end to end: each run is the `run` of its seed,
//! the output does not depend on threads or shards, bad input exits 2 naming it, and
//! `--plot` writes well-formed SVG with a series per arm.

use crate::support::{lines, rltutor, stdout_of, temp_dir, text};

/// A small Taxi comparison: tabular, fast, no solved check.
const TAXI: &[&str] = &[
    "compare",
    "--env",
    "Taxi-v3",
    "--agent",
    "q-learning",
    "--vary",
    "alpha=0.1,0.5",
    "--seeds",
    "3",
    "--first-seed",
    "40",
    "--episodes",
    "150",
    "--eval-episodes",
    "20",
];

/// A REINFORCE comparison on CartPole with its default budget: the solved check stops runs.
const REINFORCE: &[&str] = &[
    "compare",
    "--env",
    "CartPole-v1",
    "--agent",
    "reinforce",
    "--vary",
    "baseline=true,false",
    "--seeds",
    "2",
    "--first-seed",
    "0",
];

fn with<'a>(base: &[&'a str], more: &[&'a str]) -> Vec<&'a str> {
    base.iter().chain(more).copied().collect()
}

/// Runs that must fail with exit 2; returns stderr.
fn refused(args: &[&str]) -> String {
    let out = rltutor(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn each_run_is_the_run_of_its_seed() {
    let shard = lines(&rltutor(&with(REINFORCE, &["--shard", "1/1"])));
    assert_eq!(shard[0]["type"], "plan");
    let runs = &shard[1..];
    assert_eq!(runs.len(), 4);
    let mut stopped = 0;
    for r in runs {
        let seed = r["seed"].as_u64().expect("a seed").to_string();
        let value = if r["arm"] == 0 {
            "baseline=true"
        } else {
            "baseline=false"
        };
        let out = rltutor(&[
            "run",
            "--env",
            "CartPole-v1",
            "--agent",
            "reinforce",
            "--seed",
            &seed,
            "--set",
            value,
            "--json",
        ]);
        let run = lines(&out);
        let summary = run.last().expect("a summary line");
        let returns: Vec<f64> = run[..run.len() - 1]
            .iter()
            .map(|l| l["return"].as_f64().expect("a return"))
            .collect();
        // Each of the compare run's fields is the `run` summary's.
        for field in [
            "/episodes",
            "/env_steps",
            "/eval/mean_return",
            "/eval/std_return",
            "/solved",
            "/stopped_at/episode",
            "/stopped_at/env_steps",
        ] {
            assert_eq!(
                r.pointer(field),
                summary.pointer(field),
                "seed {seed} {value} {field}"
            );
        }
        let compared: Vec<f64> = r["returns"]
            .as_array()
            .expect("returns")
            .iter()
            .map(|x| x.as_f64().expect("a number"))
            .collect();
        assert_eq!(compared, returns, "seed {seed} {value}");
        stopped += usize::from(!r["stopped_at"].is_null());
    }
    assert!(stopped > 0, "the solved check stopped none of the runs: {runs:?}");
}

#[test]
fn the_numbers_do_not_depend_on_threads() {
    let one = stdout_of(&with(TAXI, &["--json", "--threads", "1"]));
    let two = stdout_of(&with(TAXI, &["--json", "--threads", "3"]));
    assert_eq!(one, two);
    let json: serde_json::Value = serde_json::from_str(&one).expect("one JSON object");
    assert_eq!(json["summary"]["arms"].as_array().map(Vec::len), Some(2));
    assert_eq!(json["summary"]["arms"][0]["runs"], 3);
}

#[test]
fn one_shard_and_three_merged_shards_give_the_same_output() {
    let dir = temp_dir();
    let whole = stdout_of(TAXI);
    let whole_json = stdout_of(&with(TAXI, &["--json"]));
    let mut files = Vec::new();
    for (i, shard) in ["1/3", "2/3", "3/3"].iter().enumerate() {
        let out = stdout_of(&with(TAXI, &["--shard", shard]));
        let path = dir.path().join(format!("shard-{i}.jsonl"));
        std::fs::write(&path, out).expect("written");
        files.push(path.display().to_string());
    }
    let single = dir.path().join("all.jsonl");
    std::fs::write(&single, stdout_of(&with(TAXI, &["--shard", "1/1"]))).expect("written");
    let merge = |files: &[String], more: &[&str]| {
        let mut args = vec!["compare", "--merge"];
        args.extend(files.iter().map(String::as_str));
        args.extend(more);
        stdout_of(&args)
    };
    // The shards in any order.
    let shuffled = [files[2].clone(), files[0].clone(), files[1].clone()];
    assert_eq!(merge(&shuffled, &[]), whole);
    assert_eq!(merge(&files, &["--json"]), whole_json);
    assert_eq!(merge(&[single.display().to_string()], &[]), whole);
    assert!(
        whole.contains("alpha=0.1") && whole.contains("alpha=0.5"),
        "{whole}"
    );
    assert!(whole.contains("3 seeds (40–42)"), "{whole}");

    // A missing shard, a shard twice, and two different comparisons are refused.
    let err = refused(&["compare", "--merge", &files[0], &files[1]]);
    assert!(err.contains("missing"), "{err}");
    let err = refused(&["compare", "--merge", &files[0], &files[0], &files[1], &files[2]]);
    assert!(err.contains("more than once"), "{err}");
    let other = dir.path().join("other.jsonl");
    let mut more = TAXI.to_vec();
    more[8] = "2";
    std::fs::write(&other, stdout_of(&with(&more, &["--shard", "1/1"]))).expect("written");
    let err = refused(&["compare", "--merge", &files[0], &other.display().to_string()]);
    assert!(err.contains("another comparison"), "{err}");
    let not_json = dir.path().join("not.jsonl");
    std::fs::write(&not_json, "hello\n").expect("written");
    let err = refused(&["compare", "--merge", &not_json.display().to_string()]);
    assert!(err.contains("not.jsonl:1") && err.contains("--shard"), "{err}");
}

#[test]
fn the_table_reports_solved_stops_and_greedy_scores() {
    let out = stdout_of(REINFORCE);
    assert!(
        out.contains("reinforce on CartPole-v1, baseline = true | false: 2 seeds (0–1) per arm"),
        "{out}"
    );
    let header = out.lines().find(|l| l.starts_with("arm")).expect("a header row");
    for column in [
        "solved",
        "stopped",
        "episodes to stop",
        "steps to stop",
        "greedy return",
    ] {
        assert!(header.contains(column), "{header}");
    }
    let row = out
        .lines()
        .find(|l| l.starts_with("baseline=true"))
        .expect("a row per arm");
    assert!(row.contains("/2"), "{row}");
    assert!(out.contains("threshold 475"), "{out}");
}

#[test]
fn bad_input_exits_2_naming_it() {
    let base = ["compare", "--env", "Taxi-v3", "--agent", "q-learning"];
    let cases: &[(&[&str], &str)] = &[
        (&["--vary", "alpah=0.1,0.2"], "alpha"),
        (
            &["--vary", "alpha=0.1,7"],
            "alpha must be a number in [0, 1], got `7`",
        ),
        (&["--vary", "alpha=0.1"], "1 value given; compare 2 to 4"),
        (&["--vary", "alpha=0.1,0.2,0.3,0.4,0.5"], "5 values given"),
        (&["--vary", "alpha=0.1,0.10"], "same value"),
        (&["--vary", "alpha=0.1,"], "empty"),
        (&["--vary", "alpha"], "KEY=VALUE"),
        (
            &["--vary", "alpha=0.1,0.2", "--seeds", "0"],
            "--seeds must be a whole number from 1 to 1000, got `0`",
        ),
        (&["--vary", "alpha=0.1,0.2", "--seeds", "1001"], "1001"),
        (
            &["--vary", "alpha=0.1,0.2,0.3,0.4", "--seeds", "600"],
            "2400 runs",
        ),
        (
            &["--vary", "alpha=0.1,0.2", "--shard", "0/3"],
            "--shard must be I/N",
        ),
        (
            &["--vary", "alpha=0.1,0.2", "--shard", "4/3"],
            "--shard must be I/N",
        ),
        (&["--vary", "alpha=0.1,0.2", "--threads", "0"], "--threads"),
        (
            &["--vary", "alpha=0.1,0.2", "--shard", "1/2", "--json"],
            "give --json, --csv and --plot to `compare --merge`",
        ),
        (
            &["--vary", "alpha=0.1,0.2", "--band", "wide"],
            "--band must be iqr",
        ),
        (&["--vary", "alpha=0.1,0.2", "--plot", "x.png"], "PNG"),
        (&["--vary", "alpha=0.1,0.2", "--plot", "x.pdf"], ".svg"),
        (
            &["--vary", "alpha=0.1,0.2", "--episodes", "-3"],
            "--episodes must be a whole number",
        ),
        (&["--vary-agent", "sarsa,sarsa"], "twice"),
        (&["--vary-agent", "dqn,a2c,ppo,reinforce"], "5 agents given"),
        (&["--vary-agent", "nope"], "unknown agent `nope`"),
        (&[], "say what to compare"),
    ];
    for (more, expected) in cases {
        let err = refused(&with(&base, more));
        assert!(err.contains(expected), "{more:?}: {err}");
    }
    // Whole command lines: another environment, no environment, and `sweep`'s grids.
    let sweep = ["sweep", "--env", "Taxi-v3", "--agent", "q-learning"];
    let lines: &[(Vec<&str>, &str)] = &[
        (
            vec![
                "compare",
                "--env",
                "Nope-v0",
                "--agent",
                "dqn",
                "--vary",
                "lr=0.001,0.01",
            ],
            "Nope-v0",
        ),
        (vec!["compare", "--vary", "alpha=0.1,0.2"], "--env"),
        (with(&sweep, &["--grid", "alpha=0.1,0.2"]), "give --grid twice"),
        (
            with(&sweep, &["--grid", "alpha=0.1,0.2", "--grid", "alpha=0.3,0.4"]),
            "twice",
        ),
    ];
    for (args, expected) in lines {
        let err = refused(args);
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}

#[test]
fn the_plot_is_an_svg_with_a_band_and_a_line_per_arm() {
    let dir = temp_dir();
    let path = dir.path().join("fig.svg");
    let path_text = path.display().to_string();
    stdout_of(&with(TAXI, &["--plot", &path_text]));
    let svg = std::fs::read_to_string(&path).expect("the plot was written");
    let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("not well-formed XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let texts: Vec<String> = root
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let has = |want: &str| texts.iter().any(|t| t.contains(want));
    assert!(
        has("q-learning on Taxi-v3, alpha = 0.1 | 0.5 · 3 seeds (40–42) per arm"),
        "{texts:?}"
    );
    assert!(
        has("training episode") && has("return (mean of the last"),
        "{texts:?}"
    );
    assert!(has("alpha=0.1") && has("alpha=0.5"), "legend: {texts:?}");
    assert!(has("inter-quartile range"), "{texts:?}");
    assert!(has("threshold 7.5"), "{texts:?}");
    // A shaded band per arm (a filled polygon with opacity), a solid line for the first.
    let bands = root
        .descendants()
        .filter(|n| n.has_tag_name("polygon") && n.attribute("opacity").is_some_and(|o| o != "1"))
        .count();
    assert_eq!(bands, 2, "{svg}");
    assert!(
        root.descendants().any(|n| n.has_tag_name("polyline")),
        "no line series"
    );

    let range = dir.path().join("range.svg");
    stdout_of(&with(
        TAXI,
        &["--plot", &range.display().to_string(), "--band", "range"],
    ));
    let svg = std::fs::read_to_string(&range).expect("written");
    assert!(svg.contains("min to max over seeds"));
}

#[test]
fn sweep_prints_rows_by_columns_and_a_csv_of_the_cells() {
    let dir = temp_dir();
    let csv = dir.path().join("sweep.csv");
    let args = [
        "sweep",
        "--env",
        "Taxi-v3",
        "--agent",
        "q-learning",
        "--grid",
        "alpha=0.1,0.9",
        "--grid",
        "epsilon=0.05,0.2,0.5",
        "--seeds",
        "2",
        "--episodes",
        "100",
        "--eval-episodes",
        "10",
        "--csv",
        &csv.display().to_string(),
    ];
    let out = stdout_of(&args);
    assert!(out.contains("alpha (rows) × epsilon (columns)"), "{out}");
    let header = out
        .lines()
        .find(|l| l.starts_with("alpha \\ epsilon"))
        .expect("the grid's header");
    for value in ["0.05", "0.2", "0.5"] {
        assert!(header.contains(value), "{header}");
    }
    let rows: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("0.1 ") || l.starts_with("0.9 "))
        .collect();
    assert_eq!(rows.len(), 4, "two tables of two rows: {out}");
    assert!(rows[0].matches("/2").count() == 3, "{}", rows[0]);
    let csv = std::fs::read_to_string(&csv).expect("the CSV was written");
    let csv: Vec<&str> = csv.lines().collect();
    assert_eq!(csv.len(), 1 + 6, "{csv:?}");
    assert!(csv[0].starts_with("alpha,epsilon,runs,solved"), "{}", csv[0]);
    assert!(csv[1].starts_with("0.1,0.05,2,"), "{}", csv[1]);
    // The same engine: the sweep's shards merge into the same table.
    let shard = stdout_of(&[&args[..15], &["--shard", "1/1"]].concat());
    let file = dir.path().join("s.jsonl");
    std::fs::write(&file, shard).expect("written");
    let merged = stdout_of(&["compare", "--merge", &file.display().to_string()]);
    assert_eq!(merged, stdout_of(&args[..15]));
}
