#include "pore/nearest.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <boost/tuple/tuple.hpp>

#include "common/error.hpp"

namespace rd::pore {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Site = boost::tuple<Point, std::int32_t>;
using Traits = CGAL::Search_traits_adapter<Site, CGAL::Nth_of_tuple_property_map<0, Site>, CGAL::Search_traits_3<K>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
}  // namespace

std::vector<std::int32_t> nearest_sites(const Eigen::Matrix3Xd& sites, const Eigen::Matrix3Xd& queries) {
  std::vector<std::int32_t> out(static_cast<std::size_t>(queries.cols()), -1);
  if (queries.cols() == 0) return out;
  if (sites.cols() == 0) throw ModelError("nearest_sites: no sites to search");
  std::vector<Site> pts;
  pts.reserve(static_cast<std::size_t>(sites.cols()));
  for (Eigen::Index i = 0; i < sites.cols(); ++i)
    pts.emplace_back(Point(sites(0, i), sites(1, i), sites(2, i)), static_cast<std::int32_t>(i));
  Search::Tree tree(pts.begin(), pts.end());
  tree.build();
  const Search::Distance distance;
  for (Eigen::Index q = 0; q < queries.cols(); ++q) {
    const Search search(tree, Point(queries(0, q), queries(1, q), queries(2, q)), 1, 0, true, distance);
    out[static_cast<std::size_t>(q)] = boost::get<1>(search.begin()->first);
  }
  return out;
}

}  // namespace rd::pore
