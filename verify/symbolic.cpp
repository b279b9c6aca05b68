#include "walkrun/verify/symbolic.h"

namespace walkrun {

// Placeholder until the GiNaC derivations land: no checks (the verify command reports zero checks as a failure).
std::vector<SymbolicCheck> symbolic_checks(int, unsigned) { return {}; }

}  // namespace walkrun
