// The binary form of LoadCadModel's answer, a model or the error loading it
// (src/cad/cad_encoding.cpp): the child's answer in the isolated read, and the model cache's file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/cad_model.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

std::string EncodeCadResult(const Result<CadModel>& result);
// Errors from the bytes themselves (cut short, left over) name `file`.
Result<CadModel> DecodeCadResult(std::string_view bytes, const std::string& file);

// LoadCadModel's read in a child process (src/cad/cad_isolated_read.cpp).
Result<CadModel> LoadCadModelIsolated(const std::filesystem::path& path,
                                      const CadLoadOptions& options);

}  // namespace plumbline
