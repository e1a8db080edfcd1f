#pragma once
// Internal to the HTTP server: the model's refusals that are the request's fault, answered as
// 422 by the handlers that run the model (the shared exception handler would answer a
// NumericalFailure with 500, as if the server had failed).

#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "http_common.hpp"

namespace hem::server::http {

// Runs `work` and returns what it returns. A TooCostly becomes 422 too_costly; a
// NumericalFailure (a method that cannot deliver for this input: the input must change)
// becomes 422 with `failure_code`.
template <class Work>
decltype(auto) answer_model_errors_as_422(Work&& work,
                                          const char* failure_code = "not_computable") {
  try {
    return work();
  } catch (const TooCostly& e) {
    throw HttpError(422, "too_costly", e.what());
  } catch (const NumericalFailure& e) {
    throw HttpError(422, failure_code, e.what());
  }
}

}  // namespace hem::server::http
