// Output stage: domus::Cloud to point-cloud files.
#pragma once
#include <string>

#include "domus/cloud.hpp"

namespace domus {

// Writes a binary PCD v0.7 (fields x y z, plus rgb and/or label when the cloud has them),
// keeping the organization (width x height) and NaN points. Throws domus::Error(permission)
// when the file cannot be written, domus::Error(empty) for a cloud without points.
void save_pcd(const Cloud& cloud, const std::string& path);

}  // namespace domus
