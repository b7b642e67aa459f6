// A small RAII layer over the SQLite3 C API, private to src/project/ (sqlite3.h stays out of the
// public headers). Failures come back as plain messages from SQLite; the project code adds the
// file name and what it was doing, so that every Error a user sees names the file.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace plumbline::sqlite {

// A prepared statement. Bind* errors are remembered and reported by the next Step, so that a
// row of binds reads as one block and is checked once.
class Statement {
 public:
  explicit Statement(sqlite3_stmt* stmt) : stmt_(stmt) {}

  // Parameters are 1-based, as in sqlite3_bind_*.
  void Bind(int i, double v) { Remember(sqlite3_bind_double(stmt_.get(), i, v)); }
  void Bind(int i, std::int64_t v) { Remember(sqlite3_bind_int64(stmt_.get(), i, v)); }
  void Bind(int i, int v) { Remember(sqlite3_bind_int64(stmt_.get(), i, v)); }
  void Bind(int i, std::string_view v);
  void BindNull(int i) { Remember(sqlite3_bind_null(stmt_.get(), i)); }

  // sqlite3_step: SQLITE_ROW, SQLITE_DONE or an error code (a failed bind included).
  int Step();
  // Steps an INSERT/UPDATE once and resets the statement for the next row; false on any error.
  bool Run();

  // Columns of the current row, 0-based. Type is SQLITE_INTEGER, _FLOAT, _TEXT, _BLOB or _NULL.
  int Type(int c) const { return sqlite3_column_type(stmt_.get(), c); }
  double Real(int c) const { return sqlite3_column_double(stmt_.get(), c); }
  std::int64_t Int(int c) const { return sqlite3_column_int64(stmt_.get(), c); }
  std::string Text(int c) const;
  // The column as a value, to ask its type and read it with one call into the statement rather
  // than two (sqlite3_column_* each take the statement's error path: a sixth of reading a
  // 1M-point project). Valid until the next Step; sqlite3_value_type/double/int64 read it.
  sqlite3_value* Value(int c) const { return sqlite3_column_value(stmt_.get(), c); }

 private:
  struct Finalize {
    void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
  };
  void Remember(int rc) {
    if (bind_rc_ == SQLITE_OK) bind_rc_ = rc;
  }
  std::unique_ptr<sqlite3_stmt, Finalize> stmt_;
  int bind_rc_ = SQLITE_OK;
};

// One connection. Statements must be destroyed before the connection is closed (Close reports
// SQLITE_BUSY otherwise); the destructor closes whatever is left with sqlite3_close_v2.
class Database {
 public:
  // sqlite3_open_v2 with `flags` (SQLITE_OPEN_READONLY, or READWRITE | CREATE). On failure
  // returns nullopt and sets `error` to SQLite's message.
  static std::optional<Database> Open(const std::filesystem::path& file, int flags,
                                      std::string& error);

  // Runs one or more statements without results; false on error (see Message()).
  bool Exec(const char* sql);
  // Prepares one statement; nullopt on error (see Message()).
  std::optional<Statement> Prepare(std::string_view sql);

  // The last error on this connection, with its extended code: "file is not a database (26)".
  std::string Message() const;
  int ExtendedCode() const { return sqlite3_extended_errcode(db_.get()); }

  // Closes now and reports whether SQLite could (every statement must be gone); false otherwise.
  bool Close();

  // sqlite3_progress_handler: `callback(context)` every `instructions` virtual-machine steps
  // (returning non-zero interrupts the statement).
  void SetProgressHandler(int instructions, int (*callback)(void*), void* context) {
    sqlite3_progress_handler(db_.get(), instructions, callback, context);
  }

 private:
  struct CloseV2 {
    void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
  };
  explicit Database(sqlite3* db) : db_(db) {}
  std::unique_ptr<sqlite3, CloseV2> db_;
};

// BEGIN IMMEDIATE on construction (check ok()); ROLLBACK on destruction unless Commit succeeded,
// so that every early return of a save undoes the transaction.
class Transaction {
 public:
  explicit Transaction(Database& db) : db_(db), open_(db.Exec("BEGIN IMMEDIATE")) {}
  ~Transaction() {
    if (open_) db_.Exec("ROLLBACK");
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  bool ok() const { return open_; }
  bool Commit() {
    if (!open_ || !db_.Exec("COMMIT")) return false;
    open_ = false;
    return true;
  }

 private:
  Database& db_;
  bool open_;
};

}  // namespace plumbline::sqlite
