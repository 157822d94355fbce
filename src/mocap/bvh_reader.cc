#include "mocap/bvh_reader.h"

#include <cmath>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"

namespace mfgp::mocap {
namespace {

constexpr int kMaxDepth = 256;  // joints nested deeper than this are refused (no real skeleton is)

class Reader {
 public:
  Reader(std::string_view text, const std::string& source) : cursor_(text), source_(source) {}

  // The next non-blank line, split into tokens; false at the end of the text.
  bool Next() {
    std::string_view line;
    while (cursor_.Next(&line)) {
      Tokenize(line, &tokens_, "\r\f\v");
      if (!tokens_.empty()) return true;
    }
    tokens_.clear();
    return false;
  }
  void Expect(std::string_view what) {
    if (!Next()) Fail("", "unexpected end of file, expected " + std::string(what));
  }
  [[noreturn]] void Fail(std::string_view token, const std::string& message) const {
    const int line = cursor_.line_number();
    throw Error(ErrorKind::kParse,
                token.empty() ? FileLine(source_, line) : FileLineToken(source_, line, std::string(token)), message);
  }
  const std::vector<std::string_view>& tokens() const { return tokens_; }
  std::string_view token(std::size_t i) const { return i < tokens_.size() ? tokens_[i] : std::string_view(); }
  double Number(std::size_t i, const char* what) const {
    double v = 0;
    if (i >= tokens_.size()) Fail("", std::string("missing ") + what);
    if (!ParseDouble(tokens_[i], &v) || !std::isfinite(v))
      Fail(tokens_[i], std::string("not a finite number: ") + what);
    return v;
  }
  void Only(std::size_t n, const char* what) const {
    if (tokens_.size() != n) Fail(tokens_[std::min(n, tokens_.size() - 1)], std::string("expected ") + what);
  }

 private:
  LineCursor cursor_;
  const std::string& source_;
  std::vector<std::string_view> tokens_;
};

std::array<double, 3> Offset(Reader& r) {
  r.Expect("OFFSET");
  if (r.token(0) != "OFFSET") r.Fail(r.token(0), "expected OFFSET x y z");
  r.Only(4, "OFFSET x y z");
  return {r.Number(1, "OFFSET x"), r.Number(2, "OFFSET y"), r.Number(3, "OFFSET z")};
}

void OpenBrace(Reader& r) {
  r.Expect("{");
  if (r.token(0) != "{") r.Fail(r.token(0), "expected { on its own line");
  r.Only(1, "{ on its own line");
}

}  // namespace

BvhFile ParseBvh(std::string_view text, const std::string& source) {
  if (LooksBinary(text)) throw Error(ErrorKind::kParse, FileLine(source, 1), "not a BVH text file (binary data)");
  Reader r(text, source);
  BvhFile bvh;
  if (!r.Next()) throw Error(ErrorKind::kParse, FileLine(source, 1), "empty BVH file");
  if (r.token(0) != "HIERARCHY") r.Fail(r.token(0), "expected HIERARCHY");
  r.Only(1, "HIERARCHY on its own line");
  r.Expect("ROOT");
  if (r.token(0) != "ROOT") r.Fail(r.token(0), "expected ROOT name");

  // The hierarchy, without recursion: `open` holds the joints whose block is open ("}" not yet read).
  std::vector<int> open;
  std::set<std::string, std::less<>> names;
  int channels = 0;
  auto begin_joint = [&](int parent) {
    r.Only(2, "a joint name (one token)");
    BvhJoint j;
    j.name = std::string(r.token(1));
    if (!names.insert(j.name).second) r.Fail(r.token(1), "joint name used twice");
    j.parent = parent;
    OpenBrace(r);
    j.offset = Offset(r);
    r.Expect("CHANNELS");
    if (r.token(0) != "CHANNELS") r.Fail(r.token(0), "expected CHANNELS n ...");
    double n = r.Number(1, "channel count");
    if (n != std::floor(n) || n < 0 || n > 6) r.Fail(r.token(1), "channel count must be 0 to 6");
    r.Only(2 + static_cast<std::size_t>(n), "as many channel names as the channel count");
    std::set<std::string_view> seen;
    for (std::size_t c = 2; c < r.tokens().size(); ++c) {
      const std::string_view t = r.token(c);
      const bool known = t.size() == 9 && (t[0] == 'X' || t[0] == 'Y' || t[0] == 'Z') &&
                         (t.substr(1) == "position" || t.substr(1) == "rotation");
      if (!known) r.Fail(t, "unknown channel (expected X|Y|Z position|rotation)");
      if (!seen.insert(t).second) r.Fail(t, "channel listed twice");
      j.channels.emplace_back(t);
    }
    channels += static_cast<int>(j.channels.size());
    bvh.joints.push_back(std::move(j));
    open.push_back(static_cast<int>(bvh.joints.size()) - 1);
    if (open.size() > static_cast<std::size_t>(kMaxDepth)) r.Fail(r.token(1), "joints nested too deeply");
  };
  begin_joint(-1);
  while (!open.empty()) {
    r.Expect("JOINT, End Site or }");
    const std::string_view t = r.token(0);
    if (t == "}") {
      r.Only(1, "} on its own line");
      open.pop_back();
    } else if (t == "JOINT") {
      begin_joint(open.back());
    } else if (t == "End") {
      if (r.token(1) != "Site") r.Fail(r.token(1), "expected End Site");
      r.Only(2, "End Site on its own line");
      BvhJoint& parent = bvh.joints[static_cast<std::size_t>(open.back())];
      if (parent.has_end_site) r.Fail(t, "a second End Site in one joint");
      OpenBrace(r);
      parent.end_offset = Offset(r);
      parent.has_end_site = true;
      r.Expect("}");
      if (r.token(0) != "}") r.Fail(r.token(0), "expected } closing the End Site");
      r.Only(1, "} on its own line");
    } else if (t == "ROOT") {
      r.Fail(t, "a second ROOT inside the hierarchy (one root only)");
    } else {
      r.Fail(t, "expected JOINT, End Site or }");
    }
  }

  r.Expect("MOTION");
  if (r.token(0) == "ROOT") r.Fail(r.token(0), "a second ROOT (one root only)");
  if (r.token(0) != "MOTION") r.Fail(r.token(0), "expected MOTION");
  r.Only(1, "MOTION on its own line");
  r.Expect("Frames: N");
  if (r.token(0) != "Frames:") r.Fail(r.token(0), "expected Frames: N");
  r.Only(2, "Frames: N");
  const double frames = r.Number(1, "frame count");
  if (frames != std::floor(frames) || frames < 1 || frames > 1e8) r.Fail(r.token(1), "frame count must be 1 or more");
  r.Expect("Frame Time: t");
  if (r.token(0) != "Frame" || r.token(1) != "Time:") r.Fail(r.token(0), "expected Frame Time: t");
  r.Only(3, "Frame Time: t");
  bvh.frame_time = r.Number(2, "frame time");
  if (!(bvh.frame_time > 0)) r.Fail(r.token(2), "frame time must be positive");
  bvh.frames = static_cast<int>(frames);

  // Rows are read before the matrix is sized, so a wrong "Frames:" cannot make us allocate.
  std::vector<double> values;
  int rows = 0;
  while (r.Next()) {
    if (rows == bvh.frames) r.Fail(r.token(0), "more frame lines than Frames: " + std::to_string(bvh.frames));
    if (static_cast<int>(r.tokens().size()) != channels) {
      r.Fail(r.token(std::min(r.tokens().size(), static_cast<std::size_t>(channels))),
             "frame " + std::to_string(rows) + " has " + std::to_string(r.tokens().size()) + " values, the hierarchy " +
                 std::to_string(channels) + " channels");
    }
    for (std::size_t c = 0; c < r.tokens().size(); ++c) values.push_back(r.Number(c, "channel value"));
    ++rows;
  }
  if (rows != bvh.frames) {
    r.Fail("", "Frames: " + std::to_string(bvh.frames) + " but " + std::to_string(rows) + " frame lines");
  }
  bvh.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(),
                                                                                                        rows, channels);
  return bvh;
}

BvhFile LoadBvh(const std::string& path) { return ParseBvh(ReadFile(path), path); }

}  // namespace mfgp::mocap
