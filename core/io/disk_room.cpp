#include "io/disk_room.h"

#include <sys/resource.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

namespace depostress {

namespace {

std::string folder_of(const std::string& path) {
  const std::filesystem::path p = std::filesystem::path(path).parent_path();
  return p.empty() ? "." : p.string();
}

// Free bytes for an unprivileged writer (f_bavail); false when the system cannot tell.
bool free_bytes(const std::string& path, std::uintmax_t& out) {
  struct statvfs s {};
  if (::statvfs(folder_of(path).c_str(), &s) != 0) return false;
  out = static_cast<std::uintmax_t>(s.f_bavail) * s.f_frsize;
  return true;
}

// The file size limit of this process (RLIM_INFINITY: none).
std::uintmax_t size_limit() {
  struct rlimit r {};
  if (::getrlimit(RLIMIT_FSIZE, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return UINTMAX_MAX;
  return r.rlim_cur;
}

std::string megabytes(std::uintmax_t b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f MB", static_cast<double>(b) / 1e6);
  return buf;
}

}  // namespace

int room_for(const std::string& path, std::uintmax_t file_size, std::uintmax_t bytes) {
  const std::uintmax_t need = bytes + kCloseReserveBytes;
  std::uintmax_t free = 0;
  if (free_bytes(path, free) && free < need) return ENOSPC;
  if (file_size + need > size_limit()) return EFBIG;
  return 0;
}

std::string room_detail(const std::string& path, std::uintmax_t file_size, std::uintmax_t bytes) {
  std::string s = "about " + megabytes(bytes) + " to write and " + megabytes(kCloseReserveBytes) + " kept to close the file";
  std::uintmax_t free = 0;
  if (free_bytes(path, free)) s += ", " + megabytes(free) + " free";
  const std::uintmax_t limit = size_limit();
  if (limit != UINTMAX_MAX) s += ", file " + megabytes(file_size) + " of the " + megabytes(limit) + " size limit";
  return s;
}

}  // namespace depostress
