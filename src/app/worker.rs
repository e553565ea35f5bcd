//! Native only: the curves traced on worker threads, so that no frame of
//! the window waits for a solver run (the browser build, single-threaded,
//! polls the tracers within a frame budget instead, see
//! [`super::compute::CurveSet::work`]).
//!
//! [`CurveWorker`]: the UI thread submits a [`Tracer`] per curve with an id and says which
//! ids it still wants, in priority order (the current K first); each worker
//! takes the most wanted tracer nobody is running, polls it for a slice of
//! about [`SLICE`], sends the points it yields back over a channel, and
//! puts it back if it is still wanted. A tracer no longer wanted is dropped
//! after its current poll (at most one solver run). The points of a curve
//! are those of the same tracer polled on the UI thread: each tracer is
//! independent and deterministic. [`SolveWorker`]: the operating point's
//! slow path, when the frame's warm Newton run finds no sane point.

use crate::continuation::{Poll, SweepPoint, Tracer};
use crate::params::Params;
use crate::solution::Solution;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a worker runs one tracer before it looks for a more wanted one.
pub const SLICE: Duration = Duration::from_millis(5);

/// What a worker sends back about a curve.
#[derive(Debug)]
pub enum Message {
    Point(u64, Box<SweepPoint>),
    Done(u64),
}

/// The jobs waiting to run, and the ids wanted.
#[derive(Default)]
struct Queue {
    waiting: Vec<(u64, Tracer)>,
    /// Ids wanted now, most wanted first.
    wanted: Vec<u64>,
    shutdown: bool,
}

impl Queue {
    /// Take the most wanted waiting job.
    fn take(&mut self) -> Option<(u64, Tracer)> {
        let rank = |id: u64| self.wanted.iter().position(|&w| w == id);
        let best = (0..self.waiting.len())
            .filter_map(|i| rank(self.waiting[i].0).map(|r| (r, i)))
            .min()?;
        Some(self.waiting.swap_remove(best.1))
    }
}

struct Shared {
    queue: Mutex<Queue>,
    wake: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Queue> {
        lock(&self.queue)
    }
}

/// Lock `m`, going on after a panic elsewhere: no thread here panics while
/// holding a lock with its data half-changed (polls and solves run
/// unlocked), so the data is consistent.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Worker threads tracing curves.
pub struct CurveWorker {
    shared: Arc<Shared>,
    rx: Receiver<Message>,
    threads: Vec<JoinHandle<()>>,
}

impl CurveWorker {
    /// Start `threads` workers (at least one).
    pub fn new(threads: usize) -> CurveWorker {
        let shared = Arc::new(Shared {
            queue: Mutex::new(Queue::default()),
            wake: Condvar::new(),
        });
        let (tx, rx) = channel();
        let threads = (0..threads.max(1))
            .map(|_| {
                let shared = Arc::clone(&shared);
                let tx = tx.clone();
                std::thread::spawn(move || work(&shared, &tx))
            })
            .collect();
        CurveWorker {
            shared,
            rx,
            threads,
        }
    }

    /// Queue a tracer under `id` (it runs once `id` is wanted).
    pub fn submit(&self, id: u64, tracer: Tracer) {
        self.shared.lock().waiting.push((id, tracer));
        self.shared.wake.notify_all();
    }

    /// The ids wanted now, most wanted first; waiting tracers of other ids
    /// are dropped, running ones when their slice ends.
    pub fn want(&self, ids: &[u64]) {
        let mut q = self.shared.lock();
        q.wanted = ids.to_vec();
        q.waiting.retain(|(id, _)| ids.contains(id));
        drop(q);
        self.shared.wake.notify_all();
    }

    /// Everything the workers sent since the last call.
    pub fn drain(&self) -> Vec<Message> {
        self.rx.try_iter().collect()
    }
}

impl Drop for CurveWorker {
    fn drop(&mut self) {
        self.shared.lock().shutdown = true;
        self.shared.wake.notify_all();
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// A worker's loop: take the most wanted job, run a slice, put it back.
fn work(shared: &Shared, tx: &Sender<Message>) {
    loop {
        let (id, mut tracer) = {
            let mut q = shared.lock();
            loop {
                if q.shutdown {
                    return;
                }
                if let Some(job) = q.take() {
                    break job;
                }
                q = shared.wake.wait(q).unwrap_or_else(|e| e.into_inner());
            }
        };
        let start = Instant::now();
        let finished = loop {
            match tracer.poll() {
                Poll::Ready(p) => {
                    if tx.send(Message::Point(id, p)).is_err() {
                        return;
                    }
                }
                Poll::Pending => {}
                Poll::Done => {
                    let _ = tx.send(Message::Done(id));
                    break true;
                }
            }
            if start.elapsed() >= SLICE {
                break false;
            }
        };
        if !finished {
            let mut q = shared.lock();
            if q.wanted.contains(&id) && !q.shutdown {
                q.waiting.push((id, tracer));
                drop(q);
                shared.wake.notify_one();
            }
        }
    }
}

/// Natively: one thread for the operating point's slow path (the cold
/// solve's fall-backs and the continuation search, up to a solve's work
/// budget), so the frame only makes the warm Newton run. Only the latest
/// request is worked on: a newer one abandons an older one between solver
/// runs of its search.
pub struct SolveWorker {
    shared: Arc<SolveShared>,
    rx: Receiver<(u64, Option<Solution>)>,
    thread: Option<JoinHandle<()>>,
}

#[derive(Default)]
struct SolveSlot {
    /// The request not yet taken.
    next: Option<(u64, Params)>,
    /// The id of the latest request (an older one still running is abandoned).
    latest: u64,
    shutdown: bool,
}

struct SolveShared {
    slot: Mutex<SolveSlot>,
    wake: Condvar,
}

impl SolveShared {
    fn lock(&self) -> MutexGuard<'_, SolveSlot> {
        lock(&self.slot)
    }
}

impl Default for SolveWorker {
    fn default() -> Self {
        Self::new()
    }
}

impl SolveWorker {
    pub fn new() -> SolveWorker {
        let shared = Arc::new(SolveShared {
            slot: Mutex::new(SolveSlot::default()),
            wake: Condvar::new(),
        });
        let (tx, rx) = channel();
        let s = Arc::clone(&shared);
        let thread = std::thread::spawn(move || solve_loop(&s, &tx));
        SolveWorker {
            shared,
            rx,
            thread: Some(thread),
        }
    }

    /// Solve `params` the slow way ([`super::compute::solve_slow`]) under
    /// `id`; any earlier request is abandoned.
    pub fn request(&self, id: u64, params: &Params) {
        let mut s = self.shared.lock();
        s.next = Some((id, params.clone()));
        s.latest = id;
        drop(s);
        self.shared.wake.notify_all();
    }

    /// Forget any request (the inputs changed to a case the frame solved).
    pub fn cancel(&self) {
        let mut s = self.shared.lock();
        s.next = None;
        s.latest = s.latest.wrapping_add(1);
    }

    /// Results since the last call: the request's id and what the slow
    /// path found (see [`super::compute::solve_slow`]).
    pub fn drain(&self) -> Vec<(u64, Option<Solution>)> {
        self.rx.try_iter().collect()
    }
}

impl Drop for SolveWorker {
    fn drop(&mut self) {
        self.shared.lock().shutdown = true;
        self.shared.wake.notify_all();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn solve_loop(shared: &SolveShared, tx: &Sender<(u64, Option<Solution>)>) {
    loop {
        let (id, params) = {
            let mut s = shared.lock();
            loop {
                if s.shutdown {
                    return;
                }
                if let Some(job) = s.next.take() {
                    break job;
                }
                s = shared.wake.wait(s).unwrap_or_else(|e| e.into_inner());
            }
        };
        let abandon = || {
            let s = shared.lock();
            s.shutdown || s.latest != id
        };
        if let Some(found) = super::compute::solve_slow(&params, &abandon)
            && tx.send((id, found)).is_err()
        {
            return;
        }
    }
}
