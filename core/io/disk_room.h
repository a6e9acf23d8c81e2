// Room for the next write, asked of the system before a frame goes to run.h5: HDF5 cannot take
// back a frame half written when the disk fills (its metadata would point at data never written),
// so the run stops *before* a frame that does not fit, keeping a reserve for closing the file
// with its time series. A quota or an I/O error cannot be foreseen this way; those surface as the
// write's own error (io/output_error.h).
#pragma once

#include <cstdint>
#include <string>

namespace depostress {

// What the run keeps free for the last time-series rows and HDF5's metadata at close [bytes].
inline constexpr std::uintmax_t kCloseReserveBytes = 256 * 1024;

// 0 when `bytes` more (plus the reserve) fit beside the file `path`, now `file_size` bytes long;
// otherwise the error number the write would meet: ENOSPC when the folder's file system has
// less free for this user, EFBIG beyond the process's file size limit (ulimit -f).
int room_for(const std::string& path, std::uintmax_t file_size, std::uintmax_t bytes);

// The same as a sentence for the message: "about 1.6 MB needed, 0.4 MB free".
std::string room_detail(const std::string& path, std::uintmax_t file_size, std::uintmax_t bytes);

}  // namespace depostress
