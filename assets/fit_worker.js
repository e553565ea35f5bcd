// The fit's Web Worker (src/app/fit_job.rs): the page posts a fit request
// (RON text); this worker loads the same module, runs the fit in it while
// the page keeps drawing, posts {evaluations, best_ssr, rows_solved, rows} as the model
// evaluations go on and {result} (RON text) at the end. The page terminates it
// when the fit is cancelled or replaced.
import init, { fit_in_worker } from "./trackturn.js";

const ready = init();

self.onmessage = async (event) => {
  await ready;
  const result = fit_in_worker(event.data, (evaluations, best_ssr, rows_solved, rows) =>
    self.postMessage({ evaluations, best_ssr, rows_solved, rows }),
  );
  self.postMessage({ result });
};
