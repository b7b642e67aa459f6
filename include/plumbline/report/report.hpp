// `plumbline report` and the window's Export buttons (issue 14): an inspection's findings written
// as DIR/<site>.bcfzip (one topic per flagged window), DIR/index.html and DIR/windows.csv.
#pragma once

#include <filesystem>
#include <string>

#include "plumbline/metric/inspect.hpp"
#include "plumbline/report/findings.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline {

struct ReportOptions {
  bool bcf = true, html = true, csv = true;
  // Also a BCF topic per measurement kept in the project (MeasurementTopics).
  bool measurements = false;
  FindingsOptions findings;  // author, date, BCF version (findings.snapshot.version), ...
  // The site's name: the BCF file's stem and the report's title.
  std::string site_name = "site";
  Status Check() const;
};

struct ReportResult {
  bool ok = false;
  std::string error;
  std::filesystem::path bcf, html, csv;  // the files written (empty: not written)
  int topics = 0;
  std::string note;  // e.g. why no BCF was written although asked for
};

// Writes the asked formats into out_dir (created). The BCF is written whole or not at all; with
// nothing flagged it is not written and `note` says so (the report and CSV still are). The IFC
// facts (project GlobalId) are read from the project's model when it is an .ifc file.
ReportResult WriteReport(const SpatialDatabase& db, const InspectionReport& inspection,
                         const std::filesystem::path& project_file,
                         const std::filesystem::path& out_dir, const ReportOptions& options);

}  // namespace plumbline
