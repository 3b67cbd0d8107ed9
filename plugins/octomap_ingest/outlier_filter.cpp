// The only translation unit of this plugin that filters with PCL.
#include "cleaning.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace aerondt::octomap_ingest {

std::vector<std::uint32_t> statisticalInliers(const std::vector<Eigen::Vector3f>& points, int k,
                                              double std_mul) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
  }
  cloud->is_dense = true;  // cleanCloud removed every non-finite point before
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(cloud);
  sor.setMeanK(k);
  sor.setStddevMulThresh(std_mul);
  pcl::Indices kept;
  sor.filter(kept);
  std::vector<std::uint32_t> out(kept.begin(), kept.end());
  return out;
}

}  // namespace aerondt::octomap_ingest
