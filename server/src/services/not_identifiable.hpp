#pragma once
// Data a method cannot take (no fixed point Q, no hydraulic loss at fn, a high band below kr):
// the data's limit, not hem's failure. One error for both faces: `hem` exits 2 (it is a
// NumericalFailure) and the REST API answers 422 not_identifiable.

#include "hem/support/error.hpp"

namespace hem::server::services {

class NotIdentifiable : public NumericalFailure {
 public:
  using NumericalFailure::NumericalFailure;
};

}  // namespace hem::server::services
