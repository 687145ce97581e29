// The two netCDF C calls every writer and reader here wraps: a status check
// that throws one line naming the file, and a text attribute.
//
//   atlas::netcdf::Check(nc_open(path.c_str(), NC_NOWRITE, &ncid), path, "cannot open");
//   atlas::netcdf::PutText(ncid, NC_GLOBAL, "title", "one orbit", path);
#ifndef ATLAS_SWEEP_NETCDF_IO_H_
#define ATLAS_SWEEP_NETCDF_IO_H_

#include <netcdf.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace atlas::netcdf {

// Throws std::runtime_error "PATH: WHAT: netCDF's message" unless NC_NOERR.
// HDF5 reports a failed write as "NetCDF: HDF error"; the system's reason (a
// full disk, a quota) is then in errno, added in brackets; errno is cleared
// after every call that succeeds so that a stale reason is never blamed.
inline void Check(int status, const std::string& path, const std::string& what) {
  const int reason = errno;
  if (status != NC_NOERR) {
    std::string message = path + ": " + what + ": " + nc_strerror(status);
    if (reason == ENOSPC || reason == EDQUOT || reason == EFBIG || reason == EIO ||
        reason == EROFS) {
      message += std::string(" (") + std::strerror(reason) + ")";
    }
    throw std::runtime_error(message);
  }
  errno = 0;
}

inline void PutText(int ncid, int varid, const char* name, std::string_view text,
                    const std::string& path) {
  Check(nc_put_att_text(ncid, varid, name, text.size(), text.data()), path,
        std::string("attribute ") + name);
}

}  // namespace atlas::netcdf

#endif  // ATLAS_SWEEP_NETCDF_IO_H_
