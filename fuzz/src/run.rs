//! Running a case: in a forked child (alarm per call, address-space limit) whose fate the parent
//! records, or in this process (for valgrind). Shrinking of failing cases.

use crate::case::Call;
use crate::exec::{Exec, Failure};
use crate::fmu::Fmu;
use std::time::{Duration, Instant};

/// Address-space limit of a child.
pub const MEMORY_LIMIT: u64 = 4 << 30;

/// How a case ended.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The call (index; `calls.len()` is the final cleanup) and the broken rule.
    pub failure: Option<(usize, Failure)>,
    /// What each call returned (when asked for).
    pub trace: Vec<String>,
}

/// Run the calls, reporting the start of each call and a failure through `emit`.
fn body(fmu: &Fmu, calls: &[Call], timeout: u32, trace: bool, emit: &mut dyn FnMut(Msg)) {
    let mut ex = Exec::new(fmu, trace);
    let flush = |ex: &mut Exec, emit: &mut dyn FnMut(Msg)| {
        if let Some(t) = ex.trace.as_mut() {
            for l in t.drain(..) {
                emit(Msg::Trace(l));
            }
        }
    };
    for (i, c) in calls.iter().enumerate() {
        emit(Msg::Start(i));
        if trace {
            emit(Msg::Trace(format!("[{i}] {}", c.show(&fmu.md))));
        }
        // SAFETY: alarm has no preconditions.
        unsafe { libc::alarm(timeout) };
        let r = ex.run(c);
        flush(&mut ex, emit);
        if let Err(f) = r {
            emit(Msg::Fail(i, f));
            break;
        }
    }
    emit(Msg::Start(calls.len()));
    // SAFETY: alarm has no preconditions.
    unsafe { libc::alarm(timeout) };
    let r = ex.finish();
    flush(&mut ex, emit);
    if let Err(f) = r {
        emit(Msg::Fail(calls.len(), f));
    }
    // SAFETY: alarm has no preconditions.
    unsafe { libc::alarm(0) };
    emit(Msg::Done);
}

enum Msg {
    Start(usize),
    Trace(String),
    Fail(usize, Failure),
    Done,
}

const MARK: char = '\u{1f}';

fn one_line(s: &str) -> String {
    s.replace(['\n', '\t'], " ")
}

fn encode(m: &Msg) -> String {
    match m {
        Msg::Start(i) => format!("{MARK}S\t{i}\n"),
        Msg::Trace(t) => format!("{MARK}T\t{}\n", one_line(t)),
        Msg::Fail(i, f) => format!("{MARK}F\t{i}\t{}\t{}\n", f.oracle, one_line(&f.detail)),
        Msg::Done => format!("{MARK}D\n"),
    }
}

fn write_all(fd: i32, mut b: &[u8]) {
    while !b.is_empty() {
        // SAFETY: b is a valid buffer of b.len() bytes.
        let n = unsafe { libc::write(fd, b.as_ptr().cast(), b.len()) };
        if n <= 0 {
            return;
        }
        b = &b[n as usize..];
    }
}

fn signal_name(s: i32) -> String {
    match s {
        libc::SIGSEGV => "SIGSEGV".into(),
        libc::SIGABRT => "SIGABRT".into(),
        libc::SIGBUS => "SIGBUS".into(),
        libc::SIGFPE => "SIGFPE".into(),
        libc::SIGILL => "SIGILL".into(),
        libc::SIGKILL => "SIGKILL".into(),
        libc::SIGALRM => "SIGALRM".into(),
        libc::SIGTRAP => "SIGTRAP".into(),
        s => format!("signal {s}"),
    }
}

/// Run a case in a forked child. The parent must be single-threaded.
pub fn forked(fmu: &Fmu, calls: &[Call], timeout: u32, trace: bool) -> Outcome {
    let mut fds = [0i32; 2];
    // SAFETY: fds has room for the two descriptors.
    if unsafe { libc::pipe(fds.as_mut_ptr()) } != 0 {
        return fuzzer_error("pipe failed");
    }
    let (rd, wr) = (fds[0], fds[1]);
    // SAFETY: this process is single-threaded (the fuzzer never starts threads), so the child
    // may allocate and run Rust code after fork.
    let pid = unsafe { libc::fork() };
    if pid < 0 {
        return fuzzer_error("fork failed");
    }
    if pid == 0 {
        // SAFETY: plain system calls on descriptors and limits this child owns.
        unsafe {
            libc::close(rd);
            libc::dup2(wr, 2);
            let lim = libc::rlimit {
                rlim_cur: MEMORY_LIMIT,
                rlim_max: MEMORY_LIMIT,
            };
            libc::setrlimit(libc::RLIMIT_AS, &lim);
        }
        body(fmu, calls, timeout, trace, &mut |m| {
            write_all(wr, encode(&m).as_bytes())
        });
        // SAFETY: leave without running destructors or atexit handlers of the parent's state.
        unsafe { libc::_exit(0) };
    }
    // SAFETY: the parent keeps only the read end.
    unsafe { libc::close(wr) };
    let mut buf = Vec::new();
    let mut hung = false;
    let quiet = Duration::from_secs(u64::from(timeout) * 2 + 2);
    let mut last = Instant::now();
    loop {
        let mut p = libc::pollfd {
            fd: rd,
            events: libc::POLLIN,
            revents: 0,
        };
        // SAFETY: p is one valid pollfd.
        let r = unsafe { libc::poll(&mut p, 1, 200) };
        if r > 0 {
            let mut chunk = [0u8; 8192];
            // SAFETY: chunk is a writable buffer of its length.
            let n = unsafe { libc::read(rd, chunk.as_mut_ptr().cast(), chunk.len()) };
            if n <= 0 {
                break;
            }
            buf.extend_from_slice(&chunk[..n as usize]);
            last = Instant::now();
        } else if last.elapsed() > quiet {
            // The child ignores its alarm: stop it.
            // SAFETY: pid is our child.
            unsafe { libc::kill(pid, libc::SIGKILL) };
            hung = true;
            break;
        }
    }
    // SAFETY: rd is ours.
    unsafe { libc::close(rd) };
    let mut status = 0;
    // SAFETY: pid is our child; status is valid.
    unsafe { libc::waitpid(pid, &mut status, 0) };
    let text = String::from_utf8_lossy(&buf);
    let mut started = 0usize;
    let mut failure = None;
    let mut done = false;
    let mut trace_lines = Vec::new();
    let mut stderr = String::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix(MARK) else {
            if !line.trim().is_empty() && stderr.len() < 2000 {
                stderr.push_str(line.trim());
                stderr.push(' ');
            }
            continue;
        };
        let mut f = rest.split('\t');
        match f.next() {
            Some("S") => started = f.next().and_then(|x| x.parse().ok()).unwrap_or(started),
            Some("T") => trace_lines.push(f.next().unwrap_or("").to_string()),
            Some("F") => {
                let i = f.next().and_then(|x| x.parse().ok()).unwrap_or(started);
                let oracle = f.next().unwrap_or("?").to_string();
                let detail = f.next().unwrap_or("").to_string();
                failure = Some((i, Failure { oracle, detail }));
            }
            Some("D") => done = true,
            _ => {}
        }
    }
    let stderr = stderr.trim().to_string();
    let with_stderr = |s: String| {
        if stderr.is_empty() {
            s
        } else {
            format!("{s}; stderr: {stderr}")
        }
    };
    if failure.is_none() {
        let signalled = libc::WIFSIGNALED(status);
        let sig = libc::WTERMSIG(status);
        if hung || (signalled && sig == libc::SIGALRM) {
            failure = Some((
                started,
                Failure {
                    oracle: "hang".into(),
                    detail: format!("no return within {timeout} s"),
                },
            ));
        } else if signalled {
            failure = Some((
                started,
                Failure {
                    oracle: "crash".into(),
                    detail: with_stderr(format!("killed by {}", signal_name(sig))),
                },
            ));
        } else if !done || libc::WEXITSTATUS(status) != 0 {
            failure = Some((
                started,
                Failure {
                    oracle: "crash".into(),
                    detail: with_stderr(format!(
                        "exited with status {}",
                        libc::WEXITSTATUS(status)
                    )),
                },
            ));
        }
    }
    Outcome {
        failure,
        trace: trace_lines,
    }
}

fn fuzzer_error(what: &str) -> Outcome {
    Outcome {
        failure: Some((
            0,
            Failure {
                oracle: "fuzzer-error".into(),
                detail: what.into(),
            },
        )),
        trace: Vec::new(),
    }
}

/// Run a case in this process (a crash or hang ends the process; meant for valgrind).
pub fn inline(fmu: &Fmu, calls: &[Call], timeout: u32, trace: bool) -> Outcome {
    let mut out = Outcome {
        failure: None,
        trace: Vec::new(),
    };
    body(fmu, calls, timeout, trace, &mut |m| match m {
        Msg::Trace(t) => out.trace.push(t),
        Msg::Fail(i, f) => out.failure = Some((i, f)),
        _ => {}
    });
    out
}

/// A shorter case that fails the same oracle (calls removed one at a time, within `budget`).
pub fn shrink(
    fmu: &Fmu,
    calls: &[Call],
    at: usize,
    oracle: &str,
    timeout: u32,
    budget: Duration,
) -> Vec<Call> {
    let t0 = Instant::now();
    let same = |c: &[Call]| {
        forked(fmu, c, timeout, false)
            .failure
            .is_some_and(|(_, f)| f.oracle == oracle)
    };
    let mut cur: Vec<Call> = calls.to_vec();
    // Everything after the failing call (except the final FreeInstance) rarely matters.
    if at + 1 < cur.len() {
        let mut cand: Vec<Call> = cur[..=at].to_vec();
        if matches!(cur.last(), Some(Call::FreeInstance)) {
            cand.push(Call::FreeInstance);
        }
        if same(&cand) {
            cur = cand;
        }
    }
    loop {
        let mut progress = false;
        let mut i = cur.len();
        while i > 0 {
            i -= 1;
            if t0.elapsed() > budget {
                return cur;
            }
            let mut cand = cur.clone();
            cand.remove(i);
            if same(&cand) {
                cur = cand;
                progress = true;
                i = i.min(cur.len());
            }
        }
        if !progress {
            return cur;
        }
    }
}
