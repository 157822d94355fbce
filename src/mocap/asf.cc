#include "mocap/asf.h"

#include <string_view>

#include "core/error.h"
#include "core/text.h"

namespace mfgp::mocap {

namespace {

class AsfParser {
 public:
  AsfParser(const std::string& text, const std::string& file) : cursor_(text), file_(file) { raw_.file = file; }

  RawSkeleton Parse(const std::string& text) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      throw Error(ErrorKind::kParse, FileLine(file_, 1), "empty ASF file");
    }
    if (LooksBinary(text)) {
      throw Error(ErrorKind::kParse, FileLine(file_, 1), "not an ASF text file (binary data)");
    }
    std::string section;
    bool in_block = false;  // inside begin ... end of :bonedata or :hierarchy
    RawBone bone;
    while (NextLine()) {
      if (tokens_.empty()) continue;
      const std::string_view first = tokens_[0];
      if (first[0] == ':') {
        if (in_block) Fail(first, "section starts before `end` of the previous block");
        section = ToLower(first);
        if (section == ":hierachy") section = ":hierarchy";  // the spec's own spelling, once
        StartSection(section);
        continue;
      }
      if (section == ":documentation" || section == ":skin") continue;
      if (section == ":units") {
        ParseUnitsLine();
      } else if (section == ":root") {
        ParseRootLine();
      } else if (section == ":bonedata") {
        if (!in_block) {
          if (ToLower(first) != "begin") Fail(first, "expected `begin` of a bone block");
          ExpectCount(1);
          bone = RawBone();
          bone.line = line_;
          in_block = true;
        } else if (ToLower(first) == "end") {
          ExpectCount(1);
          FinishBone(&bone);
          in_block = false;
        } else {
          ParseBoneLine(&bone);
        }
      } else if (section == ":hierarchy") {
        if (!in_block) {
          if (ToLower(first) != "begin") Fail(first, "expected `begin` of the hierarchy");
          in_block = true;
        } else if (ToLower(first) == "end") {
          in_block = false;
        } else {
          RawHierarchyLine h;
          h.line = line_;
          h.parent = std::string(tokens_[0]);
          if (tokens_.size() < 2) Fail(first, "hierarchy line names a parent but no children");
          for (std::size_t i = 1; i < tokens_.size(); ++i) h.children.emplace_back(tokens_[i]);
          raw_.hierarchy.push_back(std::move(h));
        }
      } else if (section.empty()) {
        Fail(first, "text before the first section keyword");
      }
      // :version and :name take their values on the keyword line (handled in StartSection).
    }
    if (in_block) {
      throw Error(ErrorKind::kParse, FileLine(file_, cursor_.line_number()),
                  "file ends inside a begin ... end block (truncated?)");
    }
    raw_.last_line = cursor_.line_number();
    return std::move(raw_);
  }

 private:
  bool NextLine() {
    std::string_view line;
    if (!cursor_.Next(&line)) return false;
    line_ = cursor_.line_number();
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    Tokenize(line, &tokens_, ",()");
    return true;
  }

  [[noreturn]] void Fail(std::string_view token, const std::string& message) const {
    throw Error(ErrorKind::kParse, FileLineToken(file_, line_, std::string(token)), message);
  }

  void ExpectCount(std::size_t n) const {
    if (tokens_.size() != n) {
      Fail(tokens_.size() > n ? tokens_[n] : tokens_.back(), "expected " + std::to_string(n - 1) + " value(s) after `" +
                                                                 std::string(tokens_[0]) + "`, found " +
                                                                 std::to_string(tokens_.size() - 1));
    }
  }

  double Number(std::size_t i) const {
    double v;
    if (!ParseDouble(tokens_[i], &v)) Fail(tokens_[i], "not a number");
    if (v != v) Fail(tokens_[i], "NaN is not allowed");
    return v;
  }

  double FiniteNumber(std::size_t i) const {
    const double v = Number(i);
    if (v - v != 0.0) Fail(tokens_[i], "non-finite value is not allowed here");
    return v;
  }

  Eigen::Vector3d Vector(std::size_t first) const {
    return Eigen::Vector3d(FiniteNumber(first), FiniteNumber(first + 1), FiniteNumber(first + 2));
  }

  void StartSection(const std::string& section) {
    const std::string_view keyword = tokens_[0];
    if (section == ":version") {
      raw_.version = tokens_.size() > 1 ? std::string(tokens_[1]) : "";
    } else if (section == ":name") {
      raw_.name = tokens_.size() > 1 ? std::string(tokens_[1]) : "";
    } else if (section == ":units" || section == ":documentation" || section == ":skin") {
    } else if (section == ":root") {
      if (raw_.has_root) Fail(keyword, "second :root section");
      raw_.has_root = true;
      raw_.root.line = line_;
    } else if (section == ":bonedata") {
      if (raw_.has_bonedata) Fail(keyword, "second :bonedata section");
      raw_.has_bonedata = true;
    } else if (section == ":hierarchy") {
      if (raw_.has_hierarchy) Fail(keyword, "second :hierarchy section");
      raw_.has_hierarchy = true;
    } else {
      Fail(keyword, "unknown section keyword");
    }
    if (section != ":version" && section != ":name" && tokens_.size() > 1) {
      Fail(tokens_[1], "unexpected text after section keyword");
    }
  }

  void ParseUnitsLine() {
    const std::string key = ToLower(tokens_[0]);
    ExpectCount(2);
    if (key == "mass") {
      raw_.mass = FiniteNumber(1);
    } else if (key == "length") {
      raw_.length = FiniteNumber(1);
      if (!(raw_.length > 0)) Fail(tokens_[1], "length unit must be positive");
    } else if (key == "angle") {
      const std::string unit = ToLower(tokens_[1]);
      if (unit == "deg") {
        raw_.angle_degrees = true;
      } else if (unit == "rad") {
        raw_.angle_degrees = false;
      } else {
        Fail(tokens_[1], "angle unit must be `deg` or `rad`");
      }
    } else {
      Fail(tokens_[0], "unknown :units entry (expected mass, length or angle)");
    }
  }

  void ParseRootLine() {
    const std::string key = ToLower(tokens_[0]);
    if (key == "order") {
      raw_.root.order.clear();
      for (std::size_t i = 1; i < tokens_.size(); ++i) {
        std::string t(tokens_[i]);
        for (char& c : t) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        if (t != "TX" && t != "TY" && t != "TZ" && t != "RX" && t != "RY" && t != "RZ") {
          Fail(tokens_[i], "unknown DOF token in root order (expected TX TY TZ RX RY RZ)");
        }
        raw_.root.order.push_back(t);
      }
    } else if (key == "axis") {
      ExpectCount(2);
      raw_.root.axis_order = std::string(tokens_[1]);
    } else if (key == "position") {
      ExpectCount(4);
      raw_.root.position = Vector(1);
    } else if (key == "orientation") {
      ExpectCount(4);
      raw_.root.orientation = Vector(1);
    } else {
      Fail(tokens_[0], "unknown :root entry (expected order, axis, position, orientation)");
    }
  }

  void ParseBoneLine(RawBone* bone) {
    const std::string key = ToLower(tokens_[0]);
    if (key == "id") {
      ExpectCount(2);
      long id;
      if (!ParseInt(tokens_[1], &id)) Fail(tokens_[1], "bone id is not an integer");
      bone->id = id;
    } else if (key == "name") {
      ExpectCount(2);
      bone->name = std::string(tokens_[1]);
      bone->name_line = line_;
    } else if (key == "direction") {
      ExpectCount(4);
      bone->direction = Vector(1);
      bone->has_direction = true;
    } else if (key == "length") {
      ExpectCount(2);
      bone->length = FiniteNumber(1);
      if (bone->length < 0) Fail(tokens_[1], "bone length is negative");
      bone->has_length = true;
    } else if (key == "axis") {
      ExpectCount(5);
      bone->axis = Vector(1);
      bone->axis_order = std::string(tokens_[4]);
      bone->has_axis = true;
    } else if (key == "dof") {
      if (!bone->dofs.empty()) Fail(tokens_[0], "second `dof` line in one bone");
      for (std::size_t i = 1; i < tokens_.size(); ++i) {
        const std::string t = ToLower(tokens_[i]);
        if (t != "rx" && t != "ry" && t != "rz" && t != "tx" && t != "ty" && t != "tz" && t != "l") {
          Fail(tokens_[i], "unknown DOF token (expected rx ry rz tx ty tz l)");
        }
        bone->dofs.push_back(t);
      }
      if (bone->dofs.empty()) Fail(tokens_[0], "`dof` lists no degrees of freedom");
      bone->dof_line = line_;
    } else if (key == "limits") {
      bone->limits_line = line_;
      AddLimits(bone, 1);
    } else if (key == "bodymass" || key == "cofmass") {
      ExpectCount(2);
      FiniteNumber(1);
    } else if (ParseDouble(tokens_[0], &scratch_) || key == "inf" || key == "-inf") {
      if (bone->limits_line == 0) Fail(tokens_[0], "number outside any bone entry");
      AddLimits(bone, 0);  // continuation line of `limits`
    } else {
      Fail(tokens_[0], "unknown bone entry");
    }
  }

  void AddLimits(RawBone* bone, std::size_t first) {
    if ((tokens_.size() - first) % 2 != 0 || tokens_.size() == first) {
      Fail(tokens_.back(), "limits come in (min max) pairs");
    }
    for (std::size_t i = first; i < tokens_.size(); i += 2) {
      bone->limits.emplace_back(Number(i), Number(i + 1));
    }
  }

  void FinishBone(RawBone* bone) {
    if (bone->name.empty()) Fail("end", "bone block has no `name`");
    if (!bone->has_direction) Fail("end", "bone '" + bone->name + "' has no `direction`");
    if (!bone->has_length) Fail("end", "bone '" + bone->name + "' has no `length`");
    if (!bone->has_axis) Fail("end", "bone '" + bone->name + "' has no `axis`");
    if (raw_.bones.size() >= kMaxBones) {
      Fail("end", "more than " + std::to_string(kMaxBones) + " bones (kMaxBones): not a motion-capture skeleton");
    }
    raw_.bones.push_back(*bone);
  }

  LineCursor cursor_;
  std::string file_;
  RawSkeleton raw_;
  std::vector<std::string_view> tokens_;
  int line_ = 0;
  double scratch_ = 0.0;
};

}  // namespace

RawSkeleton ParseAsf(const std::string& text, const std::string& file_name) {
  AsfParser parser(text, file_name);
  return parser.Parse(text);
}

}  // namespace mfgp::mocap
