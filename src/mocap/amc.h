// Acclaim AMC motion files <-> Motion, for a given Skeleton.
//
// Reading: optional '#' comments, then `:FULLY-SPECIFIED` and `:DEGREES` / `:RADIANS` (when
// absent, the skeleton's angle unit), then samples: a line holding only the frame number, followed
// by one line per bone with DOFs, `name v1 v2 ...` in that bone's dof order. Bones are looked up
// by name (any line order). Every bone with DOFs must appear exactly once per frame; frame numbers
// must be consecutive (they need not start at 1). Values must be finite numbers. Errors are
// Error(kParse) naming file, line and token.
#pragma once

#include <string>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::mocap {

Motion ParseAmc(const std::string& text, const std::string& file_name, const Skeleton& skeleton);
Motion LoadMotion(const std::string& path, const Skeleton& skeleton);

// The number of frames of an AMC file, counted by its frame-number lines (a line holding one
// integer) without reading the values or needing the skeleton: ParseAmc's count for every file it
// accepts. For planning which process loads which clip (io::CountClipFrames). Error(kIo) when the
// file cannot be read.
int CountAmcFrames(const std::string& path);

// AMC text in degrees, frames numbered from motion.first_frame_number, bones in skeleton order,
// fixed precision (6 decimals).
std::string FormatAmc(const Skeleton& skeleton, const Motion& motion);
// Written atomically (core/atomic_file.h).
void WriteAmc(const std::string& path, const Skeleton& skeleton, const Motion& motion);

}  // namespace mfgp::mocap
