#pragma once
// The commands' JSON writer: io/json_writer.hpp's, under the name the commands use.

#include "io/json_writer.hpp"

namespace tandem::cli {

using io::JsonWriter;

}  // namespace tandem::cli
