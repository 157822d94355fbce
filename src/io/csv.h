// CSV output of feature matrices: a header of column names, then one row per frame, with columns
// naming the clip and frame. Numbers with 9 significant digits.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mfgp::io {

struct FeatureBlock {
  std::string clip;                 // clip name for the `clip` column
  std::vector<long> frames;         // `frame` column: row index in the working clip
  std::vector<long> source_frames;  // `source_frame` column: AMC frame number
  Eigen::MatrixXd values;           // rows = frames, columns = names
};

std::string FormatFeatureCsv(const std::vector<std::string>& names, const std::vector<FeatureBlock>& blocks);

// Quotes a CSV field when it holds a comma, quote or newline.
std::string CsvField(const std::string& text);

}  // namespace mfgp::io
