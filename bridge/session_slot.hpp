#pragma once
/// The Session the desktop app drives and the runner that steps it, as the SessionController
/// holds them for its adapters: both null until a model loads. The adapters are built with a
/// reference to the slot and read it at each call.
///
/// Threading: GUI thread only.

#include <memory>

#include "core/session/session.hpp"
#include "core/session/session_runner.hpp"

namespace hg {

struct SessionSlot {
  std::unique_ptr<Session> session;
  std::unique_ptr<SessionRunner> runner;  ///< steps `session`; reset before it
};

}  // namespace hg
