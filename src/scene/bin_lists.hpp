#pragma once
//! \file bin_lists.hpp
//! Private: the cluster refinements with neighbour lists the caller already has
//! (segmentTableTop computes the lists of one radius and frame once and shares them). Each is
//! the public function of the same name (convex_merge.hpp, refine.hpp) with `lists` = the
//! Neighbours(bin_centres, radius, include_self) that function would build itself (radius: the
//! options' connect_radius, include_self false; binNormals: `radius`, include_self true);
//! nullptr builds them.

#include <Eigen/Core>
#include <vector>

#include "cloud_index.hpp"
#include "mop/scene/convex_merge.hpp"
#include "mop/scene/refine.hpp"

namespace mop::scene::detail {

std::vector<Eigen::Vector3f> binNormals(const std::vector<Eigen::Vector3f>& bin_centres,
                                        const std::vector<float>& bin_weights,
                                        const Eigen::Vector3f& viewpoint, double radius,
                                        const Neighbours* lists);
std::vector<int> mergeConvexFragments(
    const std::vector<Eigen::Vector3f>& bin_centres, const std::vector<float>& bin_weights,
    const std::vector<int>& bin_labels, const Eigen::Vector3f& viewpoint,
    const ConvexMergeOptions& options, const std::vector<Eigen::Vector3f>& bin_colors,
    const std::vector<Eigen::Vector3f>* bin_normals, const Neighbours* lists);
std::vector<int> splitAtSupportFaces(const std::vector<Eigen::Vector3f>& centres_in_table,
                                     const std::vector<Eigen::Vector3f>& normals_in_table,
                                     const std::vector<float>& bin_weights,
                                     const std::vector<int>& bin_labels,
                                     const SupportSplitOptions& options, const Neighbours* lists);
std::vector<int> mergeContainerParts(const std::vector<Eigen::Vector3f>& centres_in_table,
                                     const std::vector<Eigen::Vector3f>& normals_in_table,
                                     const std::vector<float>& bin_weights,
                                     const std::vector<int>& bin_labels,
                                     const ContainerMergeOptions& options, const Neighbours* lists);

}  // namespace mop::scene::detail
