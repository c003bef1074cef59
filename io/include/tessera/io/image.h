// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Labeled-image files by extension (case-insensitive): `.nrrd`, `.nhdr` (NRRD), `.inr`,
/// `.inr.gz` (INRIMAGE-4).

#include <string>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Reads a labeled image, choosing the reader by the file extension.
/// \throws InvalidInput on an unknown extension or any error of the chosen reader.
LabelImage read_image(const std::string& path);

/// Writes a labeled image with default options: NRRD int32 gzip (`.nrrd`), INR (`.inr`, uint8
/// when every label fits, else int32) or gzip INR (`.inr.gz`).
/// \throws InvalidInput on an unknown extension, an inconsistent image, or a write error.
void write_image(const std::string& path, const LabelImage& img);

}  // namespace tessera::io
