#include "sweeps/campaign/task_status.hpp"

#include "engine/errors.hpp"

namespace attain {

TaskStatus TaskStatus::finished(StopReason reason) {
  return TaskStatus{is_converged(reason) ? TaskKind::kOk : TaskKind::kStopped, reason, {}};
}

TaskStatus TaskStatus::failure(std::string why, StopReason reason) {
  return TaskStatus{TaskKind::kFailed, reason, std::move(why)};
}

std::string TaskStatus::text() const {
  std::string s;
  switch (kind) {
    case TaskKind::kOk:
      s = "ok: " + std::string(to_string(reason));
      break;
    case TaskKind::kStopped:
      s = "stopped: " + std::string(to_string(reason));
      break;
    case TaskKind::kFailed:
      s = "failed: " + message;
      break;
  }
  if (s.size() > kMaxStatusLength) {
    std::size_t cut = kMaxStatusLength;
    // Not inside a UTF-8 character: back off over continuation bytes (10xxxxxx).
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0u) == 0x80u) --cut;
    s.resize(cut);
  }
  return s;
}

TaskStatus TaskStatus::from_record(bool failed, int stop_reason, const std::string& text) {
  if (stop_reason < 0 || stop_reason > static_cast<int>(StopReason::kNumericalFailure))
    throw InputError("stop_reason", std::to_string(stop_reason) + " is not a known stop reason");
  const auto reason = static_cast<StopReason>(stop_reason);
  if (!failed) return finished(reason);
  static const std::string prefix = "failed: ";
  return failure(text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : text, reason);
}

}  // namespace attain
