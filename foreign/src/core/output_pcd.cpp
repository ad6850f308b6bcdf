// Writing clouds as PCD (PCL's writer; binary, so that a cloud round-trips bit for bit).
#include <cstdio>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "domus/error.hpp"
#include "domus/output.hpp"

namespace domus {
namespace {

template <class P>
void fill_and_save(const Cloud& c, const std::string& path) {
  pcl::PointCloud<P> pc;
  pc.width = c.width;
  pc.height = c.height;
  pc.is_dense = false;
  pc.points.resize(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    P& p = pc.points[i];
    p.x = c.xyz[i].x();
    p.y = c.xyz[i].y();
    p.z = c.xyz[i].z();
    if constexpr (std::is_same_v<P, pcl::PointXYZL> || std::is_same_v<P, pcl::PointXYZRGBL>) p.label = c.label[i];
    if constexpr (std::is_same_v<P, pcl::PointXYZRGB> || std::is_same_v<P, pcl::PointXYZRGBL>) {
      p.rgba = 0xFF000000u | c.rgb[i];
    }
  }
  if (pcl::io::savePCDFileBinary(path, pc) != 0)
    throw Error(ErrorKind::permission, "cannot write '" + path + "' (a full disk, or not writable)", path);
}

}  // namespace

void save_pcd(const Cloud& c, const std::string& path) {
  if (c.size() == 0) throw Error(ErrorKind::empty, "cannot write an empty cloud to '" + path + "'", path);
  if (std::size_t(c.width) * c.height != c.size())
    throw Error(ErrorKind::domain, "cloud width x height does not match its size", path);
  // A failed write (a full disk) leaves no partial file behind: it would pass for a scene.
  try {
    if (c.has_label() && c.has_rgb()) fill_and_save<pcl::PointXYZRGBL>(c, path);
    else if (c.has_label()) fill_and_save<pcl::PointXYZL>(c, path);
    else if (c.has_rgb()) fill_and_save<pcl::PointXYZRGB>(c, path);
    else fill_and_save<pcl::PointXYZ>(c, path);
  } catch (const pcl::IOException& e) {
    std::remove(path.c_str());
    std::string why = e.detailedMessage();
    if (const auto at = why.find('['); at != std::string::npos) why.erase(0, at);  // PCL's ": : [...]"
    throw Error(ErrorKind::permission, "cannot write '" + path + "' (a full disk, or not writable): " + why, path);
  } catch (const Error&) {
    std::remove(path.c_str());
    throw;
  }
}

}  // namespace domus
