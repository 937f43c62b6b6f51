//! How long the tutor takes to draw: a full lesson frame at 120x40 into a TestBackend
//! (target ≤ 1 ms), the worker's snapshot of a session, and the start-up path to the
//! first frame (lessons parsed, the lesson built, one frame drawn; target < 100 ms).
//!
//! `cargo bench --bench ui`

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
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

criterion_group!(benches, draw, snapshot, first_frame);
criterion_main!(benches);
