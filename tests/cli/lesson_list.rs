//! The built-in lesson list (`BUILTIN` in `src/lesson/builtin.rs`) and the folder `lessons/`
//! are the same lessons: every file is listed once, every row names a file that exists and
//! embeds that file's text, in the order of the files' numbers, and a file's name `NN-id`
//! agrees with its `order` and `id`.

use rltutor::lesson;
use std::path::Path;

/// The `.toml` files of `lessons/`, by name.
fn lesson_folder_files() -> Vec<String> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("lessons");
    let mut names: Vec<String> = std::fs::read_dir(&folder)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", folder.display()))
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".toml"))
        .collect();
    names.sort();
    names
}

/// `NN-id.toml` as its number and id.
fn number_and_id(file: &str) -> (u32, &str) {
    file.strip_suffix(".toml")
        .and_then(|stem| stem.split_once('-'))
        .and_then(|(number, id)| Some((number.parse().ok()?, id)))
        .unwrap_or_else(|| panic!("lessons/{file}: the name must be NN-id.toml"))
}

/// The built-in rows' file names, without `lessons/`.
fn listed_files() -> Vec<&'static str> {
    lesson::builtin_files()
        .iter()
        .map(|(name, _)| {
            name.strip_prefix("lessons/")
                .unwrap_or_else(|| panic!("{name}: a built-in lesson is in lessons/"))
        })
        .collect()
}

#[test]
fn every_lesson_file_is_listed_once_and_every_row_is_a_file() {
    let files = lesson_folder_files();
    let listed = listed_files();
    for file in &files {
        let times = listed.iter().filter(|l| *l == file).count();
        assert_eq!(
            times, 1,
            "lessons/{file} is listed {times} times in BUILTIN (src/lesson/builtin.rs); a lesson is one row"
        );
    }
    for row in &listed {
        assert!(
            files.iter().any(|f| f == row),
            "BUILTIN lists lessons/{row}, which is not a file of lessons/"
        );
    }
}

#[test]
fn the_rows_are_in_the_order_of_the_files_numbers() {
    let numbers: Vec<u32> = listed_files().iter().map(|f| number_and_id(f).0).collect();
    assert!(
        numbers.windows(2).all(|w| w[0] < w[1]),
        "BUILTIN is not in the order of its files' numbers: {numbers:?}"
    );
}

#[test]
fn each_row_embeds_its_file_whose_id_and_order_are_its_name() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (name, text) in lesson::builtin_files() {
        let on_disk = std::fs::read_to_string(folder.join(name)).unwrap();
        assert!(
            *text == on_disk,
            "the text BUILTIN embeds as {name} is not that file's"
        );
        let table: toml::Table = toml::from_str(text).unwrap();
        let file = name.strip_prefix("lessons/").unwrap();
        let (number, id) = number_and_id(file);
        assert_eq!(
            table.get("id").and_then(toml::Value::as_str),
            Some(id),
            "{name}: the id is the name's"
        );
        assert_eq!(
            table.get("order").and_then(toml::Value::as_integer),
            Some(i64::from(number)),
            "{name}: the order is the name's number"
        );
    }
}
