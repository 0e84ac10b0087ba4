#pragma once
/// Progress reporting and cancellation for long work (registration, sampling, retiming).
/// core defines the interface; widgets implement it with a dialog, the CLI with nothing.

#include <atomic>
#include <cstddef>
#include <string_view>

namespace hg {

/// Receives progress from a long computation. Threading: called on the thread that runs the
/// computation; implementations that touch a GUI must marshal to the GUI thread themselves.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// Reports `done` of `total` units of the named stage. Returns false to request cancellation.
  virtual bool update(std::string_view stage, std::size_t done, std::size_t total) = 0;
};

/// A sink that never cancels and reports nowhere.
class NullProgress final : public ProgressSink {
 public:
  bool update(std::string_view, std::size_t, std::size_t) override { return true; }
};

/// A sink cancelled from another thread through cancel(); safe to call from any thread.
class CancelFlag final : public ProgressSink {
 public:
  void cancel() { m_cancelled.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return m_cancelled.load(std::memory_order_relaxed); }
  bool update(std::string_view, std::size_t, std::size_t) override { return !cancelled(); }

 private:
  std::atomic<bool> m_cancelled{false};
};

}  // namespace hg
