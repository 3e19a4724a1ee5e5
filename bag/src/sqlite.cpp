#include "sqlite.hpp"

#include <cstdio>
#include <fstream>
#include <system_error>

#include "seal/bag/metadata.hpp"

namespace seal::bag::detail {
namespace {

// For a db sqlite calls corrupt: when the file is shorter than its header says (a truncated
// copy or an interrupted transfer), the sizes that show it; else "".
std::string truncation_hint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char header[100] = {};
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return "";
  // SQLite file format: page size at offset 16 (big-endian, 1 = 65536), page count at 28.
  std::uint64_t page_size = (std::uint64_t{header[16]} << 8) | header[17];
  if (page_size == 1) page_size = 65536;
  const std::uint64_t pages = (std::uint64_t{header[28]} << 24) |
                              (std::uint64_t{header[29]} << 16) | (std::uint64_t{header[30]} << 8) |
                              header[31];
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || pages == 0 || size >= pages * page_size) return "";
  return "; its header gives " + std::to_string(pages) + " pages of " + std::to_string(page_size) +
         " bytes (" + std::to_string(pages * page_size) + " bytes) but the file has " +
         std::to_string(size) + " bytes: truncated";
}

}  // namespace

Database::Database(const std::filesystem::path& file, bool read_only) : file_(file) {
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(file.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    try {
      fail(rc, read_only ? "opening it" : "creating it");
    } catch (...) {
      sqlite3_close_v2(db_);  // a failed open still allocates the handle
      db_ = nullptr;
      throw;
    }
  }
  sqlite3_extended_result_codes(db_, 1);
}

Database::~Database() {
  if (db_ != nullptr) sqlite3_close_v2(db_);
}

void Database::close() {
  if (db_ == nullptr) return;
  const int rc = sqlite3_close(db_);
  if (rc != SQLITE_OK) fail(rc, "closing it");
  db_ = nullptr;
}

void Database::fail(int rc, const std::string& what) const {
  const std::string sqlite_text = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
  const std::string name = file_.string();
  switch (rc & 0xff) {
    case SQLITE_NOTADB:
      throw BagError(name + ": not an SQLite database (sqlite: " + sqlite_text + ")");
    case SQLITE_CORRUPT:
      throw BagError(name + ": corrupt SQLite database while " + what + " (sqlite: " + sqlite_text +
                     ")" + truncation_hint(file_));
    default: throw BagError(name + ": " + what + " failed (sqlite: " + sqlite_text + ")");
  }
}

void Database::exec(const std::string& sql, const std::string& what) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message);
  sqlite3_free(message);  // sqlite3_errmsg still holds the text
  if (rc != SQLITE_OK) fail(rc, what);
}

Statement Database::prepare(const std::string& sql, const std::string& what) {
  sqlite3_stmt* statement = nullptr;
  const int rc =
      sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &statement, nullptr);
  if (rc != SQLITE_OK) fail(rc, what);
  return Statement(*this, statement, what);
}

Statement::Statement(Database& db, sqlite3_stmt* statement, std::string what)
    : db_(&db), statement_(statement), what_(std::move(what)) {}

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), statement_(other.statement_), what_(std::move(other.what_)) {
  other.statement_ = nullptr;
}

Statement::~Statement() {
  if (statement_ != nullptr) sqlite3_finalize(statement_);
}

void Statement::bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(statement_, index, value);
  if (rc != SQLITE_OK) db_->fail(rc, what_);
}

void Statement::bind(int index, const std::string& value) {
  const int rc = sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                                   SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) db_->fail(rc, what_);
}

void Statement::bind(int index, std::span<const std::uint8_t> value) {
  // SQLITE_STATIC: the caller's bytes stay valid until step() has copied them into the page. An
  // empty span may have no data pointer, which sqlite would bind as NULL: bind a zero-length blob.
  const int rc = value.empty() ? sqlite3_bind_zeroblob(statement_, index, 0)
                               : sqlite3_bind_blob64(statement_, index, value.data(), value.size(),
                                                     SQLITE_STATIC);
  if (rc != SQLITE_OK) db_->fail(rc, what_);
}

void Statement::bind_null(int index) {
  const int rc = sqlite3_bind_null(statement_, index);
  if (rc != SQLITE_OK) db_->fail(rc, what_);
}

bool Statement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->fail(rc, what_);
}

void Statement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}

std::int64_t Statement::int64(int column) const { return sqlite3_column_int64(statement_, column); }

double Statement::real(int column) const { return sqlite3_column_double(statement_, column); }

std::string Statement::text(int column) const {
  const auto* p = sqlite3_column_text(statement_, column);
  const int n = sqlite3_column_bytes(statement_, column);
  return p != nullptr ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n))
                      : std::string();
}

std::span<const std::uint8_t> Statement::blob(int column) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(statement_, column));
  const int n = sqlite3_column_bytes(statement_, column);
  return {p, static_cast<std::size_t>(n)};
}

}  // namespace seal::bag::detail
