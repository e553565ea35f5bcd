// The page's Web Worker: the same module as the page, loaded once, for
// either of two jobs (src/app/web_workers.rs, src/app/fit_job.rs):
//
// - {kind: "trace", id, request}: trace a curve (request: RON text of a
//   TraceRequest). The tracer is stepped in slices of SLICE_MS; after each,
//   {kind: "points", id, points (RON text), done} is posted and the worker
//   takes its messages before the next slice, so {kind: "stop", id} or a
//   newer "trace" (which replaces the curve) waits at most one slice.
// - {kind: "fit", request}: run a fit to its end (one call: the optimiser
//   has no slices), posting {evaluations, best_ssr, rows_solved, rows} as the
//   evaluations go on and {result} (RON text) at the end. The page reuses
//   the worker for the next fit, and terminates it to cancel one.
import init, { fit_in_worker, TraceJob } from "./trackturn.js";

const ready = init();
const SLICE_MS = 8;

let job = null; // { id, tracer }
let tracing = false;

// Let the worker's queued messages in (a message to ourselves: unlike
// setTimeout(0) it is not clamped to 4 ms).
const channel = new MessageChannel();
let wake = null;
channel.port1.onmessage = () => wake && wake();
const takeMessages = () =>
  new Promise((resolve) => {
    wake = resolve;
    channel.port2.postMessage(null);
  });

async function trace() {
  tracing = true;
  while (job) {
    const current = job;
    const points = current.tracer.run_for(SLICE_MS);
    const done = current.tracer.done();
    self.postMessage({ kind: "points", id: current.id, points, done });
    if (done) {
      current.tracer.free();
      if (job === current) job = null;
    }
    await takeMessages();
  }
  tracing = false;
}

self.onmessage = async (event) => {
  await ready;
  const m = event.data;
  if (m.kind === "trace") {
    if (job) job.tracer.free();
    job = { id: m.id, tracer: new TraceJob(m.request) };
    if (!tracing) trace();
  } else if (m.kind === "stop") {
    if (job && job.id === m.id) {
      job.tracer.free();
      job = null;
    }
  } else if (m.kind === "fit") {
    const result = fit_in_worker(m.request, (evaluations, best_ssr, rows_solved, rows) =>
      self.postMessage({ evaluations, best_ssr, rows_solved, rows }),
    );
    self.postMessage({ result });
  }
};
