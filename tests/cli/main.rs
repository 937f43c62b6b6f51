//! The command line end to end: every test here runs the real `rltutor` binary.

#[path = "../support/mod.rs"]
mod support;

mod claim_measures;
mod class_report;
mod compare;
mod course_controls;
mod env_cli;
mod env_errors;
mod env_gymnasium;
mod faults;
mod faults_more;
mod faults_save;
mod imitation_cli;
mod lesson_compare;
mod lesson_docs;
mod lesson_files;
mod lesson_list;
mod lesson_players;
mod lesson_verify;
mod max_bias_cli;
mod minatar_cli;
mod planning_cli;
mod ppo_cli;
mod progress_challenges;
mod progress_commands;
mod progress_readonly;
mod readme;
mod run_cli;
mod run_neural;
mod scripts;
mod teacher_scripts;
mod teachers_progress;
