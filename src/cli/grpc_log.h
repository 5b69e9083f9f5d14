// SPDX-License-Identifier: Apache-2.0
#pragma once
// For the two gRPC programs (adom-server, adom-client): gRPC's own log lines ("E1220 ...
// ssl_transport_security.cc ...") go to spdlog at debug level, so that a failure reads as our
// sentence, not a library dump before it. `--log-level debug` (the server) shows them; so does
// gRPC's own GRPC_VERBOSITY, which leaves gRPC's logging as it is.

#include <grpc/support/log.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace adom::cli {

inline void route_grpc_log_to_debug() {
  if (std::getenv("GRPC_VERBOSITY")) return;
  gpr_set_log_function([](gpr_log_func_args* a) {
    spdlog::debug("grpc {}:{}: {}", a->file ? a->file : "", a->line, a->message ? a->message : "");
  });
}

}  // namespace adom::cli
