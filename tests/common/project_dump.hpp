// What the kill tests share: every table of a project file as text, and where to kill a save. For
// the kill tests (tests/cli/cli_kill_test.cpp, tests/app/app_writers_gui_test.cpp): two files hold
// the same content when their dumps are equal.
#pragma once

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <set>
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
    // A WITHOUT ROWID table (schema v7's per-flight tables) has no rowid; it is read in its
    // primary key's order, which is as fixed.
    if (sqlite3_prepare_v2(db, ("SELECT * FROM \"" + table + "\" ORDER BY rowid").c_str(), -1, &s,
                           nullptr) != SQLITE_OK &&
        sqlite3_prepare_v2(db, ("SELECT * FROM \"" + table + "\"").c_str(), -1, &s, nullptr) !=
            SQLITE_OK)
      out += "cannot read: " + std::string(sqlite3_errmsg(db)) + "\n";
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

// The step count a save printed with PLUMBLINE_KILL_SAVE_AT=count ("plumbline: save steps: K"
// in `log`); 0 when it printed none.
inline long long SaveStepsIn(const std::string& log) {
  const std::string key = "plumbline: save steps: ";
  const std::size_t at = log.rfind(key);
  return at == std::string::npos ? 0 : std::stoll(log.substr(at + key.size()));
}

// The save steps to kill at: `spread` of them evenly from the first to the last, and each of the
// last eight, which are the save's stages after the tables (the stamp, COMMIT, closing, the lock,
// the permissions, the rename, the folder's sync).
inline std::set<long long> KillSteps(long long steps, int spread) {
  std::set<long long> chosen;
  for (int i = 0; i < spread; ++i) chosen.insert(1 + i * (steps - 1) / (spread - 1));
  for (long long step = std::max(1LL, steps - 7); step <= steps; ++step) chosen.insert(step);
  return chosen;
}

}  // namespace plumbline::test
