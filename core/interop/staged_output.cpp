#include "interop/staged_output.h"

#include <atomic>
#include <system_error>
#include <unistd.h>

#include "common/error.h"
#include "drive/atomic_file.h"

namespace digihead {

namespace fs = std::filesystem;

StagedOutput::StagedOutput(fs::path root) : m_root(std::move(root)) {
  static std::atomic<int> next{0};
  std::error_code ec;
  fs::create_directories(m_root, ec);
  if (ec) throw OutputError(m_root.string(), "cannot create the folder: " + ec.message());
  m_staging = m_root / (".digihead-staging-" + std::to_string(::getpid()) + "-" + std::to_string(next++));
  fs::create_directory(m_staging, ec);
  if (ec) throw OutputError(m_staging.string(), "cannot create the staging folder: " + ec.message());
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  fs::remove_all(m_staging, ec);  // after commit() it is empty or gone
}

fs::path StagedOutput::prepare(const fs::path& relative) {
  const fs::path staged = m_staging / relative;
  std::lock_guard lock(m_mutex);
  std::error_code ec;
  fs::create_directories(staged.parent_path(), ec);
  if (ec) throw OutputError((m_root / relative).string(), "cannot create the staging folder: " + ec.message());
  m_files.push_back(relative);
  return staged;
}

void StagedOutput::write(const fs::path& relative, std::span<const unsigned char> bytes) {
  const fs::path staged = prepare(relative);
  try {
    writeFileAtomically(staged, bytes, WriteDurability::Deferred);
  } catch (const OutputError& e) {
    throw OutputError((m_root / relative).string(), e.what());
  }
}

void StagedOutput::write(const fs::path& relative, std::string_view text) {
  write(relative, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

fs::path StagedOutput::streamPath(const fs::path& relative) { return prepare(relative); }

void StagedOutput::commit() {
  std::lock_guard lock(m_mutex);
  for (const fs::path& relative : m_files) {
    const fs::path final = m_root / relative;
    std::error_code ec;
    fs::create_directories(final.parent_path(), ec);
    if (!ec) fs::rename(m_staging / relative, final, ec);
    if (ec) throw OutputError(final.string(), "cannot move the finished file into place: " + ec.message());
  }
  std::error_code ec;
  fs::remove_all(m_staging, ec);
  syncOutputs(m_root);
}

}  // namespace digihead
