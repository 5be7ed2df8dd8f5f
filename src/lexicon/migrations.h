#pragma once
// The lexicon's schema, as numbered migrations (docs/studio.md, "Schema").
// PRAGMA user_version holds the number of migrations applied; each migration
// runs in its own transaction together with the version bump, so a crash
// leaves the file at one version or the next, never between.

#include "handshape/core/result.h"

#include <sqlite3.h>

namespace handshape::lexicon_detail {

/// The version this build writes: the number of migrations.
int latestSchemaVersion();
/// Registers the SQL functions the schema uses (handshape_fold).
void registerFunctions(sqlite3* db);
/// PRAGMA user_version, or -1 when it cannot be read.
int userVersion(sqlite3* db);
/// Applies migrations user_version+1 .. target. Asserts target <= latest.
Status migrate(sqlite3* db, int target);

}  // namespace handshape::lexicon_detail
