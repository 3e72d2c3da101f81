// Inputs and outputs that a shared machine produces: a disk that fills up while an episode file is
// written, a FIFO or a device given as an input, an attribute that is an array, more threads than
// the machine can start. Each gives a clean error and loses nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "cli.h"
#include "config/config.h"
#include "core/errors.h"
#include "core/files.h"
#include "datasets/episodes.h"
#include "datasets/generate.h"
#include "datasets/h5.h"
#include "policies/builtin.h"
#include "temp_dir.h"

using namespace cdas;
namespace fs = std::filesystem;
using test_util::temp_dir;

namespace {

std::string generate(const fs::path& path, int shard = 0, int shards = 1) {
  Config c = parse_config("grid: {rows: 8, cols: 8}\nsensing: {sigma: 0.0625}\n", "t");
  c.data.episodes = 60;
  c.data.steps = 20;
  c.data.label_samples = 8;
  c.threads = 1;
  PolicyRegistry r;
  register_search_policies(r);
  GenerateOptions o;
  o.progress = false;
  o.out = path.string();
  o.shard_index = shard;
  o.shard_count = shards;
  return generate_episodes(c, r, o).path;
}

// The names in `dir` other than `keep`: temporary files a failed write left behind.
std::vector<std::string> leftovers(const fs::path& dir, const std::set<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (!keep.count(e.path().filename().string())) out.push_back(e.path().filename().string());
  return out;
}

}  // namespace

TEST(HostileInputs, AnAttributeThatIsAnArrayIsRefusedByName) {
  const fs::path dir = temp_dir("attr_array");
  const std::string path = generate(dir / "e.h5");
  {
    h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(H5Adelete(f.id(), "grid_rows"), 0);
    const hsize_t n = 1000;
    h5::Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    h5::Handle a(H5Acreate2(f.id(), "grid_rows", H5T_NATIVE_INT64, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::vector<std::int64_t> values(n, 8);
    ASSERT_GE(H5Awrite(a.id(), H5T_NATIVE_INT64, values.data()), 0);
  }
  try {
    EpisodeFile::open(path);
    FAIL() << "an array attribute was read as a scalar";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("attribute 'grid_rows' is not a single value (it holds 1000)"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(HostileInputs, AFifoOrAFolderIsRefusedBeforeItIsOpened) {
  const fs::path dir = temp_dir("fifo");
  const fs::path fifo = dir / "episodes.h5";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    EpisodeFile::open(fifo.string());  // would block on open() until a writer came
    FAIL() << "a FIFO was opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + fifo.string() + "': is a FIFO, not a regular file"), std::string::npos)
        << e.what();
  }
  try {
    parse_config("base: " + fifo.string() + "\n", "t.yaml");
    FAIL() << "a FIFO was read as a config";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  try {
    EpisodeFile::open(dir.string());
    FAIL() << "a folder was opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(HostileInputs, MoreThreadsThanTheMachineCanUseAreRefusedWhenTheConfigIsRead) {
  try {
    parse_config("threads: 4096\n", "t.yaml");
    FAIL() << "threads: 4096 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'threads': 4096 is more than 4 x the"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(parse_config("threads: 2\n", "t.yaml"));
}

#if defined(CDAS_BIN) && defined(CDAS_SOURCE_DIR)
// generate, merge and select on a disk that fills up: exit 1 with the path and the reason, the
// earlier file of the same name byte for byte as it was, and no temporary file left.
TEST(HostileInputs, AFullDiskLeavesThePreviousEpisodeFileAndNoTemporary) {
  const fs::path dir = temp_dir("full_disk");
  generate(dir / "a.h5", 0, 2);
  generate(dir / "b.h5", 1, 2);
  const std::string before = read_file((dir / "a.h5").string());
  fs::copy_file(dir / "a.h5", dir / "out.h5");
  const std::set<std::string> keep = {"a.h5", "b.h5", "out.h5"};
  const fs::path log_path = dir.string() + ".log";  // outside the folder that full_disk.sh replaces
  const std::vector<std::string> commands = {
      "generate -q --set grid.rows=8 --set grid.cols=8 --set data.episodes=400 --set data.steps=20 --set threads=1 -o out.h5",
      "merge a.h5 b.h5 -o out.h5",
      "select b.h5 --recovered-within 20 --append a.h5 --overwrite -o out.h5",
  };
  for (const auto& cmd : commands) {
    const int rc = test_util::run_cli_on_full_disk(40, dir, cmd, log_path);
    const std::string log = read_file(log_path.string());
    EXPECT_EQ(rc, 1) << cmd << "\n" << log;
    EXPECT_NE(log.find("out.h5"), std::string::npos) << log;
    EXPECT_TRUE(log.find("No space left on device") != std::string::npos || log.find("File too large") != std::string::npos)
        << log;
    EXPECT_EQ(read_file((dir / "out.h5").string()), before) << cmd;
    EXPECT_EQ(leftovers(dir, keep), std::vector<std::string>{}) << cmd;
  }
  fs::remove_all(dir);
  fs::remove(log_path);
}
#endif
