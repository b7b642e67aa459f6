// Every table of a project file as text, for the kill tests (tests/cli/cli_kill_test.cpp,
// tests/app/app_writers_gui_test.cpp): two files hold the same content when their dumps are equal.
#pragma once

#include <sqlite3.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace plumbline::test {

// A registration report without its timings, which differ between runs.
inline std::string WithoutTimings(const std::string& report_json) {
  nlohmann::json j = nlohmann::json::parse(report_json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return report_json;
  j.erase("timings_ms");
  return j.dump();
}

// Every table's rows as text, in a fixed order; the save's own stamp (meta revision, saved_at,
// saved_by), the measurements' creation times and the registration's timings are left out, as
// they differ between runs.
inline std::string DumpTables(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return "cannot open";
  }
  std::vector<std::string> tables;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT name FROM sqlite_master WHERE type='table' ORDER BY name", -1, &s,
                     nullptr);
  while (sqlite3_step(s) == SQLITE_ROW)
    tables.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
  sqlite3_finalize(s);
  std::string out;
  for (const std::string& table : tables) {
    out += "[" + table + "]\n";
    sqlite3_prepare_v2(db, ("SELECT * FROM \"" + table + "\" ORDER BY rowid").c_str(), -1, &s,
                       nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::string row;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        if (std::string(sqlite3_column_name(s, c)) == "created") continue;
        const unsigned char* text = sqlite3_column_text(s, c);
        const std::string value = text ? reinterpret_cast<const char*>(text) : "NULL";
        row += (std::string(sqlite3_column_name(s, c)) == "report_json" ? WithoutTimings(value)
                                                                        : value) +
               "|";
      }
      if (table == "meta" && (row.rfind("revision|", 0) == 0 || row.rfind("saved_at|", 0) == 0 ||
                              row.rfind("saved_by|", 0) == 0))
        continue;
      out += row + "\n";
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return out;
}

}  // namespace plumbline::test
