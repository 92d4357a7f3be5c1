#pragma once
// HDF5 files from a recipe: a text of one object per line, from which the fuzz targets of the
// HDF5 readers make a well-formed file. A fuzzer then mutates what our readers interpret (shapes,
// types, values, attributes, links) instead of the bytes of HDF5's own format, whose corruption
// HDF5 1.10 does not always survive itself. tests/fuzz/h5_to_recipe.py writes the recipe of an
// existing file (the seed corpus).
//
//   d PATH TYPE SHAPE VALUE...       a dataset; TYPE f64 f32 i64 i32 i8 u64 u8
//   d PATH str TEXT                  a scalar fixed-length string dataset
//   a PATH NAME TYPE SHAPE VALUE...  a numeric attribute of the group or dataset at PATH
//   a PATH NAME str TEXT             a scalar fixed-length string attribute
//   a PATH NAME vstr TEXT            a scalar variable-length string attribute
//   g PATH                           a group
//   l PATH TARGET                    a soft link
//
// SHAPE is "-" (scalar), "null" (no elements) or the dimensions joined by 'x' ("57x3", "0").
// The values fill the elements in turn and repeat; a dataset of more than kMaxWrittenElements
// elements is chunked and left to its fill value, so a small recipe can declare a huge one.
// Intermediate groups are made; TEXT is the rest of the line with "\n" and "\\" escaped. A line
// HDF5 refuses (a name taken, a bad path) is skipped.
#include <cstddef>
#include <string>
#include <string_view>

namespace roughgas::fuzz {

inline constexpr std::size_t kMaxWrittenElements = std::size_t{1} << 20;

// Writes the file that `recipe` describes to `path`, replacing any file there; throws
// std::runtime_error when the file cannot be created.
void write_h5_recipe(std::string_view recipe, const std::string& path);

}  // namespace roughgas::fuzz
