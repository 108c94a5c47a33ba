#include "drive/unreadable_frames.h"

namespace digihead {

cv::Mat UnreadableFrames::read(FrameSource& source, int frame, FrameMode mode) {
  try {
    return source.read(frame, mode);
  } catch (const UnreadableFrameError& e) {
    handle(e);
    return {};
  }
}

void UnreadableFrames::handle(const UnreadableFrameError& e) {
  if (m_policy == UnreadableFramePolicy::Fail) throw e;
  // The message without the "file: frame N: " prefix InputError puts in what().
  std::string reason = e.what();
  const std::string prefix = e.file() + ": " + e.where() + ": ";
  if (reason.compare(0, prefix.size(), prefix) == 0) reason.erase(0, prefix.size());
  const std::lock_guard lock(m_mutex);
  m_frames.try_emplace(e.frame(), SkippedFrame{e.frame(), e.file(), std::move(reason)});
}

std::vector<SkippedFrame> UnreadableFrames::skipped() const {
  const std::lock_guard lock(m_mutex);
  std::vector<SkippedFrame> out;
  out.reserve(m_frames.size());
  for (const auto& [f, s] : m_frames) out.push_back(s);
  return out;
}

std::size_t UnreadableFrames::count() const {
  const std::lock_guard lock(m_mutex);
  return m_frames.size();
}

bool UnreadableFrames::contains(int frame) const {
  const std::lock_guard lock(m_mutex);
  return m_frames.count(frame) > 0;
}

std::string UnreadableFrames::summary(std::size_t maxListed) const {
  const auto list = skipped();
  if (list.empty()) return {};
  std::string out = "skipped " + std::to_string(list.size()) + " unreadable frame" + (list.size() == 1 ? "" : "s") + ": ";
  for (std::size_t i = 0; i < list.size() && i < maxListed; ++i) {
    if (i) out += "; ";
    out += list[i].file + " (frame " + std::to_string(list[i].frame) + "): " + list[i].reason;
  }
  if (list.size() > maxListed) out += "; and " + std::to_string(list.size() - maxListed) + " more";
  return out;
}

}  // namespace digihead
