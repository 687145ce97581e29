#include "sweep/results/netcdf_io.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/invariants.h"
#include "files/owned_files.h"

namespace atlas::netcdf {

void PutBodyAttributes(int ncid, const Body& body, const std::string& path) {
  const Vec3& I = body.inertia;
  const Vec3& mu = body.mu;
  const double inertia[3] = {I[0], I[1], I[2]}, moment[3] = {mu[0], mu[1], mu[2]};
  PutNumbers(ncid, NC_GLOBAL, "inertia", inertia, path);
  PutNumbers(ncid, NC_GLOBAL, "mu", moment, path);
  PutText(ncid, NC_GLOBAL, "regime", Regime(body), path);
}

AtomicNetcdf::AtomicNetcdf(std::string path)
    : path_(std::move(path)), temporary_(TemporaryPathFor(path_).string()) {
  // HDF5 reports a missing directory as "Permission denied".
  const std::filesystem::path directory = std::filesystem::path(path_).parent_path();
  std::error_code unknown;
  if (!directory.empty() && !std::filesystem::is_directory(directory, unknown)) {
    throw std::runtime_error(path_ + ": cannot create: no directory '" + directory.string() + "'");
  }
  // NC_NOCLOBBER creates exclusively (HDF5's H5F_ACC_EXCL, O_CREAT|O_EXCL),
  // so a file or link someone planted at the temporary's predictable name is
  // refused, not followed and truncated; it is not ours to remove.
  const int status = nc_create(temporary_.c_str(), NC_NETCDF4 | NC_NOCLOBBER, &ncid_);
  if (status != NC_NOERR && status != NC_EEXIST) {
    // A failed create (a full disk) may leave the file, and no destructor
    // runs for a constructor that throws.
    const int reason = errno;
    std::remove(temporary_.c_str());
    errno = reason;
  }
  Check(status, path_, "cannot create");
}

AtomicNetcdf::~AtomicNetcdf() {
  // Removed before it is closed: HDF5 may crash closing a file whose writes
  // failed (a full disk), and must not leave it behind then.
  if (!temporary_.empty()) std::remove(temporary_.c_str());
  if (ncid_ >= 0) nc_close(ncid_);
}

void AtomicNetcdf::Commit() {
  const int id = ncid_;
  ncid_ = -1;
  Check(nc_close(id), path_, "cannot close");
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(path_ + ": cannot write: " + std::strerror(errno));
  }
  temporary_.clear();
  SyncDirectory(DirectoryOf(path_));  // the rename is durable only then
}

ComponentDimension DefineComponents(int ncid, const std::string& path) {
  ComponentDimension c;
  Check(nc_def_dim(ncid, "component", 3, &c.dim), path, "dimension component");
  Check(nc_def_var(ncid, "component", NC_INT, 1, &c.dim, &c.var), path, "variable component");
  PutText(ncid, c.var, "long_name", "vector component in the body frame (1, 2, 3)", path);
  PutText(ncid, c.var, "units", "1", path);
  return c;
}

void PutComponents(int ncid, const ComponentDimension& components, const std::string& path) {
  const int values[3] = {1, 2, 3};
  Check(nc_put_var_int(ncid, components.var, values), path, "component");
}

}  // namespace atlas::netcdf
