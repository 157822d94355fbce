// CSV output of feature matrices (io/csv.h).
#include <catch2/catch.hpp>

#include "io/csv.h"

using namespace mfgp;

TEST_CASE("feature CSV: header, one row per frame with clip and frame columns, quoted fields", "[io][csv]") {
  io::FeatureBlock a;
  a.clip = "02_01";
  a.frames = {1, 2};
  a.source_frames = {5, 9};
  a.values = (Eigen::MatrixXd(2, 2) << 0.5, -1.25, 1.0 / 3.0, 1e-12).finished();
  io::FeatureBlock b;
  b.clip = "odd, \"name\"";
  b.frames = {1};
  b.source_frames = {1};
  b.values = (Eigen::MatrixXd(1, 2) << 7, 8).finished();
  const std::string csv = io::FormatFeatureCsv({"x", "y,z"}, {a, b});
  CHECK(csv ==
        "clip,frame,source_frame,x,\"y,z\"\n"
        "02_01,1,5,0.5,-1.25\n"
        "02_01,2,9,0.333333333,1e-12\n"
        "\"odd, \"\"name\"\"\",1,1,7,8\n");
  CHECK(io::CsvField("plain") == "plain");
  CHECK(io::CsvField("a\nb") == "\"a\nb\"");
  CHECK(io::FormatFeatureCsv({"x"}, {}) == "clip,frame,source_frame,x\n");
}
