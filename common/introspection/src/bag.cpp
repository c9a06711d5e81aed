#include "cell/introspection/bag.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <chrono>

namespace cell::introspection {

namespace {

const char* kSchema = R"(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT UNIQUE NOT NULL, type_name TEXT NOT NULL,
                    reliable INTEGER NOT NULL, transient_local INTEGER NOT NULL,
                    type_identifier BLOB, type_object BLOB, type_information BLOB, type_idl TEXT);
CREATE TABLE types(type_name TEXT NOT NULL, type_identifier BLOB PRIMARY KEY, type_object BLOB NOT NULL);
CREATE TABLE samples(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL REFERENCES topics(id),
                     recv_ns INTEGER NOT NULL, source_ns INTEGER NOT NULL, data BLOB NOT NULL);
CREATE INDEX samples_by_time ON samples(recv_ns);
)";

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw BagError(std::string("sqlite: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() { return s_; }
  void blob(int i, const std::vector<uint8_t>& b) {
    if (b.empty())
      sqlite3_bind_null(s_, i);
    else
      sqlite3_bind_blob(s_, i, b.data(), static_cast<int>(b.size()), SQLITE_TRANSIENT);
  }
  void text(int i, const std::string& t) { sqlite3_bind_text(s_, i, t.c_str(), -1, SQLITE_TRANSIENT); }
  void run() {
    if (sqlite3_step(s_) != SQLITE_DONE) throw BagError(std::string("sqlite: ") + sqlite3_errmsg(db_));
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

std::vector<uint8_t> column_blob(sqlite3_stmt* s, int i) {
  const auto* p = static_cast<const uint8_t*>(sqlite3_column_blob(s, i));
  const int n = sqlite3_column_bytes(s, i);
  return p ? std::vector<uint8_t>(p, p + n) : std::vector<uint8_t>();
}

std::string column_text(sqlite3_stmt* s, int i) {
  const auto* p = sqlite3_column_text(s, i);
  return p ? reinterpret_cast<const char*>(p) : "";
}

}  // namespace

BagWriter::BagWriter(const std::string& path, int domain) {
  if (access(path.c_str(), F_OK) == 0) throw BagError(path + " already exists (not overwritten)");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError("cannot create " + path + ": " + why);
  }
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  exec(kSchema);
  const int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  exec("INSERT INTO meta VALUES('format', 'cell-bag 1'), ('created_ns', '" + std::to_string(now) + "'), ('domain', '" +
       std::to_string(domain) + "'), ('recorder', 'cellctl record')");
  if (sqlite3_prepare_v2(db_, "INSERT INTO samples(topic_id, recv_ns, source_ns, data) VALUES(?, ?, ?, ?)", -1,
                         &insert_, nullptr) != SQLITE_OK)
    throw BagError(std::string("sqlite: ") + sqlite3_errmsg(db_));
}

BagWriter::~BagWriter() {
  try {
    commit();
  } catch (const std::exception&) {
  }
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

void BagWriter::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "?";
    sqlite3_free(err);
    throw BagError("sqlite: " + why);
  }
}

int64_t BagWriter::add_topic(const BagTopic& t) {
  Statement s(db_,
              "INSERT INTO topics(name, type_name, reliable, transient_local, type_identifier, type_object, "
              "type_information, type_idl) VALUES(?, ?, ?, ?, ?, ?, ?, ?)");
  s.text(1, t.name);
  s.text(2, t.type_name);
  sqlite3_bind_int(s.get(), 3, t.reliable ? 1 : 0);
  sqlite3_bind_int(s.get(), 4, t.transient_local ? 1 : 0);
  s.blob(5, t.type_identifier);
  s.blob(6, t.type_object);
  s.blob(7, t.type_information);
  if (t.type_idl.empty())
    sqlite3_bind_null(s.get(), 8);
  else
    s.text(8, t.type_idl);
  s.run();
  return sqlite3_last_insert_rowid(db_);
}

void BagWriter::set_type_idl(int64_t topic_id, const std::string& idl) {
  Statement s(db_, "UPDATE topics SET type_idl = ? WHERE id = ?");
  s.text(1, idl);
  sqlite3_bind_int64(s.get(), 2, topic_id);
  s.run();
}

void BagWriter::add_type(const BagType& t) {
  Statement s(db_, "INSERT OR IGNORE INTO types(type_name, type_identifier, type_object) VALUES(?, ?, ?)");
  s.text(1, t.type_name);
  s.blob(2, t.type_identifier);
  s.blob(3, t.type_object);
  s.run();
}

void BagWriter::append(const BagSample& smp) {
  if (!in_transaction_) {
    exec("BEGIN");
    in_transaction_ = true;
  }
  sqlite3_reset(insert_);
  sqlite3_bind_int64(insert_, 1, smp.topic_id);
  sqlite3_bind_int64(insert_, 2, smp.recv_ns);
  sqlite3_bind_int64(insert_, 3, smp.source_ns);
  sqlite3_bind_blob(insert_, 4, smp.data.data(), static_cast<int>(smp.data.size()), SQLITE_STATIC);
  if (sqlite3_step(insert_) != SQLITE_DONE) throw BagError(std::string("sqlite: ") + sqlite3_errmsg(db_));
}

void BagWriter::commit() {
  if (!in_transaction_) return;
  in_transaction_ = false;
  exec("COMMIT");
}

BagReader::BagReader(const std::string& path) {
  if (access(path.c_str(), R_OK) != 0) throw BagError("cannot read " + path);
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError("cannot open " + path);
  }
  sqlite3_stmt* s = nullptr;
  bool ok = sqlite3_prepare_v2(db_, "SELECT value FROM meta WHERE key='format'", -1, &s, nullptr) == SQLITE_OK &&
            sqlite3_step(s) == SQLITE_ROW && column_text(s, 0) == "cell-bag 1";
  sqlite3_finalize(s);
  if (!ok) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(path + " is not a cellctl recording (no meta format 'cell-bag 1')");
  }
}

BagReader::~BagReader() { sqlite3_close(db_); }

std::vector<BagTopic> BagReader::topics() const {
  Statement s(db_,
              "SELECT id, name, type_name, reliable, transient_local, type_identifier, type_object, "
              "type_information, type_idl FROM topics ORDER BY id");
  std::vector<BagTopic> out;
  while (sqlite3_step(s.get()) == SQLITE_ROW) {
    BagTopic t;
    t.id = sqlite3_column_int64(s.get(), 0);
    t.name = column_text(s.get(), 1);
    t.type_name = column_text(s.get(), 2);
    t.reliable = sqlite3_column_int(s.get(), 3) != 0;
    t.transient_local = sqlite3_column_int(s.get(), 4) != 0;
    t.type_identifier = column_blob(s.get(), 5);
    t.type_object = column_blob(s.get(), 6);
    t.type_information = column_blob(s.get(), 7);
    t.type_idl = column_text(s.get(), 8);
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<BagType> BagReader::types() const {
  Statement s(db_, "SELECT type_name, type_identifier, type_object FROM types");
  std::vector<BagType> out;
  while (sqlite3_step(s.get()) == SQLITE_ROW)
    out.push_back({column_text(s.get(), 0), column_blob(s.get(), 1), column_blob(s.get(), 2)});
  return out;
}

std::vector<BagSample> BagReader::samples(const std::vector<int64_t>& topic_ids) const {
  Statement s(db_, "SELECT topic_id, recv_ns, source_ns, data FROM samples ORDER BY recv_ns, id");
  std::vector<BagSample> out;
  while (sqlite3_step(s.get()) == SQLITE_ROW) {
    BagSample b;
    b.topic_id = sqlite3_column_int64(s.get(), 0);
    if (!topic_ids.empty()) {
      bool wanted = false;
      for (auto id : topic_ids) wanted = wanted || id == b.topic_id;
      if (!wanted) continue;
    }
    b.recv_ns = sqlite3_column_int64(s.get(), 1);
    b.source_ns = sqlite3_column_int64(s.get(), 2);
    b.data = column_blob(s.get(), 3);
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace cell::introspection
