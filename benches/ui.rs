//! How long the tutor takes to draw: a full lesson frame at 120x40 into a TestBackend
//! (target ≤ 1 ms), the worker's snapshot of a session, the start-up path to the
//! first frame (lessons parsed, the lesson built, one frame drawn; target < 100 ms), and
//! the comparison view of 2 arms × 10 seeds of DQN on CartPole (target: a frame ≤ 1 ms
//! while the runs train).
//!
//! `cargo bench --bench ui` (`-- comparison` for the comparison's cases alone);
//! `RLTUTOR_BENCH_CPU_TIME=1` measures the comparison's cases in this thread's on-CPU time
//! (the frame's own cost, whatever else holds the cores) instead of wall time.

#[path = "../engine/benches/support/cpu_time.rs"]
mod cpu_time;

use criterion::Criterion;
use criterion::measurement::Measurement;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use rltutor::app::compare::Stage;
use rltutor::app::{App, Driver, Key, ProgressLink};
use rltutor::train::runner::{Budget, Command, Runner};
use std::hint::black_box;

fn lesson_app(id: &str, pages: usize, episodes: usize) -> App {
    let mut app = App::new(
        rltutor::lesson::builtin(),
        Driver::Inline,
        ProgressLink::in_memory(),
    );
    app.open_lesson_id(id).expect("a built-in lesson");
    for _ in 0..pages {
        app.handle_key(Key::Right);
    }
    app.command(Command::Train(Budget::Episodes(episodes)));
    app
}

fn draw(c: &mut Criterion) {
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).unwrap();
    let taxi = lesson_app("taxi", 4, 300);
    c.bench_function("draw taxi q-learning lesson 120x40", |b| {
        b.iter(|| {
            terminal.draw(|f| rltutor::ui::draw(black_box(&taxi), f)).unwrap();
        })
    });
    let lake = lesson_app("frozen-lake", 0, 300);
    c.bench_function("draw frozen-lake q-table lesson 120x40", |b| {
        b.iter(|| {
            terminal.draw(|f| rltutor::ui::draw(black_box(&lake), f)).unwrap();
        })
    });
    let mut big = Terminal::new(TestBackend::new(160, 48)).unwrap();
    c.bench_function("draw frozen-lake q-table lesson 160x48", |b| {
        b.iter(|| {
            big.draw(|f| rltutor::ui::draw(black_box(&lake), f)).unwrap();
        })
    });
}

fn snapshot(c: &mut Criterion) {
    let lesson = rltutor::lesson::builtin()
        .into_iter()
        .find(|l| l.id == "taxi")
        .unwrap();
    let spec = rltutor::app::run_spec(lesson.setup_at(4));
    let mut runner = Runner::new(spec);
    runner.apply(Command::Train(Budget::Episodes(300)));
    c.bench_function("worker snapshot of a taxi q-learning session", |b| {
        b.iter(|| black_box(runner.snapshot_mut()))
    });
}

fn first_frame(c: &mut Criterion) {
    c.bench_function("start-up to first lesson frame 120x40", |b| {
        b.iter(|| {
            let mut app = App::new(
                rltutor::lesson::builtin(),
                Driver::Inline,
                ProgressLink::in_memory(),
            );
            app.open_lesson_id("taxi").unwrap();
            let mut terminal = Terminal::new(TestBackend::new(120, 40)).unwrap();
            terminal.draw(|f| rltutor::ui::draw(&app, f)).unwrap();
        })
    });
}

/// The cartpole-dqn page comparing Huber with MSE (2 arms × 10 seeds), its comparison
/// started (`x`, then `s`).
fn dqn_comparison(driver: Driver) -> App {
    let mut app = App::new(rltutor::lesson::builtin(), driver, ProgressLink::in_memory());
    app.open_lesson_id("cartpole-dqn").expect("a built-in lesson");
    let pages = &app.lesson.as_ref().unwrap().lesson.pages;
    let page = pages
        .iter()
        .position(|p| p.compare.is_some())
        .expect("cartpole-dqn has a comparison page");
    for _ in 0..page {
        app.handle_key(Key::Right);
    }
    app.handle_key(Key::Char('x'));
    app.handle_key(Key::Char('s'));
    let plan = app
        .compare_view()
        .and_then(|v| v.plan())
        .expect("the comparison started");
    assert_eq!(plan.total_runs(), 20, "the page's preset is 2 arms × 10 seeds");
    app
}

/// The comparison view's frame: drawn at 80x24 and 160x48 once all 20 runs are in (each
/// curve as long as its run: about 200–700 episodes), and the app's per-frame update
/// (`tick`, which takes the newest progress) plus a draw while the 20 runs train on
/// background threads — the tutor's situation, with the bench competing for the cores.
fn comparison<M: Measurement + 'static>(c: &mut Criterion<M>) {
    let mut done = dqn_comparison(Driver::Inline);
    while done.compare_view().map(|v| v.stage()) != Some(Stage::Ended) {
        done.tick();
    }
    let summary = done
        .compare_view()
        .and_then(|v| v.progress.as_ref()?.summary.as_ref());
    let episodes = summary
        .and_then(|s| s.curves.as_ref())
        .map_or(0, |c| c.x[c.x.len() - 1]);
    println!("comparison: 20 runs in, the longest of {episodes} episodes");
    for (w, h) in [(80, 24), (160, 48)] {
        let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
        c.bench_function(&format!("comparison draw dqn 2x10 ended {w}x{h}"), |b| {
            b.iter(|| {
                terminal.draw(|f| rltutor::ui::draw(black_box(&done), f)).unwrap();
            })
        });
    }
    let mut live = dqn_comparison(Driver::Thread);
    let mut terminal = Terminal::new(TestBackend::new(160, 48)).unwrap();
    c.bench_function(
        "comparison frame (tick + draw) while 2x10 dqn runs train 160x48",
        |b| {
            b.iter(|| {
                live.tick();
                terminal.draw(|f| rltutor::ui::draw(black_box(&live), f)).unwrap();
            })
        },
    );
    let progress = live.compare_view().and_then(|v| v.progress.as_ref());
    println!(
        "comparison: {} of 20 runs were in when the live frames were measured",
        progress.map_or(0, |p| p.done)
    );
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    draw(&mut c);
    snapshot(&mut c);
    first_frame(&mut c);
    if cpu_time::wanted() {
        let mut on_cpu = Criterion::default()
            .with_measurement(cpu_time::ThreadCpuTime)
            .configure_from_args();
        comparison(&mut on_cpu);
        on_cpu.final_summary();
    } else {
        comparison(&mut c);
    }
    c.final_summary();
}
