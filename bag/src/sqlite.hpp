// A thin RAII layer over the SQLite C API whose every failure is a BagError naming the db file,
// what was being done and sqlite's own error text.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace seal::bag::detail {

class Statement;

class Database {
 public:
  // Opens `file` read-only, or creates it (it must not exist) for writing.
  Database(const std::filesystem::path& file, bool read_only);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Runs SQL without results; `what` says what it does, for the error message.
  void exec(const std::string& sql, const std::string& what);
  [[nodiscard]] Statement prepare(const std::string& sql, const std::string& what);
  // Closes the db, reporting a failure (e.g. an unfinalized statement).
  void close();

  // Throws the BagError for sqlite result `rc` while doing `what`.
  [[noreturn]] void fail(int rc, const std::string& what) const;

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] sqlite3* handle() const { return db_; }

 private:
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(Database& db, sqlite3_stmt* statement, std::string what);
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  ~Statement();

  void bind(int index, std::int64_t value);
  void bind(int index, const std::string& value);
  void bind(int index, std::span<const std::uint8_t> value);
  void bind_null(int index);
  // true: a row is ready; false: done. Throws BagError on a failure.
  bool step();
  void reset();

  [[nodiscard]] bool is_null(int column) const;
  [[nodiscard]] std::int64_t int64(int column) const;
  [[nodiscard]] double real(int column) const;
  [[nodiscard]] std::string text(int column) const;
  [[nodiscard]] std::span<const std::uint8_t> blob(int column) const;

 private:
  Database* db_;
  sqlite3_stmt* statement_;
  std::string what_;
};

}  // namespace seal::bag::detail
