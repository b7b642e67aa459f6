// Reading BCF-XML from an archive's files (2.1 and 3.0; other tools' files included, whose
// viewpoint files may have any name). Private to src/bcf.
#pragma once

#include <map>
#include <string>

#include "plumbline/bcf/bcf.hpp"

namespace plumbline::bcf_detail {

using Files = std::map<std::string, std::string>;  // path inside the archive -> bytes

// `source` names the archive in messages.
Result<BcfArchive> ParseBcfFiles(const Files& files, const std::string& source);

}  // namespace plumbline::bcf_detail
