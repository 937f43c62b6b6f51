//! A criterion measurement of this thread's on-CPU time (`CLOCK_THREAD_CPUTIME_ID`, 64-bit
//! Linux), shared by the benches that offer `RLTUTOR_BENCH_CPU_TIME=1`: on a shared machine
//! wall time counts the moments other processes hold the core; on-CPU time does not.

use criterion::measurement::{Measurement, ValueFormatter, WallTime};

/// This thread's time on a CPU, in nanoseconds (Linux).
pub struct ThreadCpuTime;

/// `struct timespec` of 64-bit Linux.
#[repr(C)]
struct Timespec {
    seconds: i64,
    nanoseconds: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, time: *mut Timespec) -> i32;
}

/// Linux's `CLOCK_THREAD_CPUTIME_ID`.
const THREAD_CPU_CLOCK: i32 = 3;

/// This thread's on-CPU nanoseconds, to the nanosecond: `clock_gettime` adds the running
/// slice, which `/proc/thread-self/schedstat` only counts at the next tick or switch (too
/// coarse for sub-millisecond frames: it read 0 for whole samples).
fn thread_cpu_ns() -> u64 {
    let mut t = Timespec {
        seconds: 0,
        nanoseconds: 0,
    };
    // SAFETY: a valid clock id and a pointer to a live timespec.
    let status = unsafe { clock_gettime(THREAD_CPU_CLOCK, &mut t) };
    assert_eq!(status, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    t.seconds as u64 * 1_000_000_000 + t.nanoseconds as u64
}

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;

    fn start(&self) -> u64 {
        thread_cpu_ns()
    }

    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns() - start
    }

    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }

    fn zero(&self) -> u64 {
        0
    }

    fn to_f64(&self, value: &u64) -> f64 {
        *value as f64
    }

    /// Nanoseconds, like wall time, so criterion's duration formatting applies.
    fn formatter(&self) -> &dyn ValueFormatter {
        WallTime.formatter()
    }
}

/// Whether `RLTUTOR_BENCH_CPU_TIME` asks for on-CPU time.
pub fn wanted() -> bool {
    std::env::var_os("RLTUTOR_BENCH_CPU_TIME").is_some_and(|v| v != "0")
}
