#pragma once
// The lexicon's tests run against both backends: a fresh SQLite file, or a
// fresh database on the throw-away PostgreSQL cluster that the ctest fixture
// "postgres" starts (tests/postgres/). With no cluster the PostgreSQL tests
// fail, naming what is missing; they are never skipped.

#include "handshape/lexicon/lexicon.h"

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace handshape::testing {

enum class TestBackend { Sqlite, Postgres };
std::string backendName(TestBackend backend);
/// How gtest prints the parameter (in test names and ctest's list).
inline void PrintTo(TestBackend backend, std::ostream* os) { *os << backendName(backend); }
/// For INSTANTIATE_TEST_SUITE_P: "sqlite", "postgresql".
struct BackendName {
  std::string operator()(const ::testing::TestParamInfo<TestBackend>& info) const {
    return backendName(info.param);
  }
};

/// The test server's connection string without a database: the environment's
/// HANDSHAPE_TEST_POSTGRES, or what the fixture wrote. Throws, saying how to
/// start it, when there is none.
std::string postgresTestServer();

/// Fresh, empty lexicon locations, removed with everything in them at the end.
class TestStorage {
 public:
  explicit TestStorage(TestBackend backend) : backend_(backend) {}
  TestStorage(const TestStorage&) = delete;
  TestStorage& operator=(const TestStorage&) = delete;
  ~TestStorage();
  TestBackend backend() const { return backend_; }
  /// A new location: a file path, or a libpq connection string to a new
  /// database (created with `encoding`, UTF8 unless a test wants another).
  std::string fresh(const std::string& encoding = "UTF8");

 private:
  TestBackend backend_;
  TempDir dir_;
  std::vector<std::string> databases_;
  int files_ = 0;
};

/// A test run once per backend (INSTANTIATE_TEST_SUITE_P over the backends):
/// its backend and fresh storage on it.
class BackendTest : public ::testing::TestWithParam<TestBackend> {
 protected:
  TestBackend backend() const { return GetParam(); }
  TestStorage storage{GetParam()};
};

/// Raw SQL on a lexicon's location, as another program would have it. One
/// connection for its lifetime (so a test can hold a transaction open).
class RawDb {
 public:
  static std::unique_ptr<RawDb> open(const std::string& location);
  virtual ~RawDb() = default;
  /// Runs statements; false (and error() says why) when they fail.
  virtual bool exec(const std::string& sql) = 0;
  /// The first column of the first row, "" when none.
  virtual std::string scalar(const std::string& sql) = 0;
  virtual std::string error() const = 0;
  /// The applied schema version, and setting it (a "newer build" file).
  virtual int schemaVersion() = 0;
  virtual void setSchemaVersion(int version) = 0;
  /// Applies the migrations up to `version` only (an older build's lexicon).
  virtual bool migrateTo(int version) = 0;
};

}  // namespace handshape::testing
