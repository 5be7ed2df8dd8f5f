#pragma once
// Small RAII helpers over the SQLite C API, private to the lexicon.

#include <cstdint>
#include <optional>
#include <sqlite3.h>
#include <string>
#include <string_view>

namespace handshape::lexicon_detail {

/// A prepared statement, finalized on destruction.
class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  bool prepared() const { return stmt_ != nullptr; }
  int prepareCode() const { return prepare_code_; }

  void bind(int index, std::int64_t value);
  void bind(int index, int value) { bind(index, static_cast<std::int64_t>(value)); }
  void bind(int index, std::string_view value);
  void bind(int index, const std::optional<std::string>& value);
  void bindNull(int index);

  /// sqlite3_step: SQLITE_ROW, SQLITE_DONE or an error code.
  int step();
  void reset();

  bool isNull(int column) const;
  std::int64_t integer(int column) const;
  std::string text(int column) const;
  int columnCount() const;
  /// The column's SQLite type (SQLITE_INTEGER, SQLITE_TEXT, ...).
  int type(int column) const;

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int prepare_code_ = SQLITE_OK;
};

/// Runs SQL with no result rows. Returns the SQLite code.
int exec(sqlite3* db, const char* sql, std::string* error = nullptr);

}  // namespace handshape::lexicon_detail
