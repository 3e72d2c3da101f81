// Data-parallel training: two processes on localhost (Gloo over loopback, started by the test with
// torchrun's variables, by the real torchrun and by Open MPI's mpirun) against one process with the
// same global batch; a rank killed mid-run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>

#include "core/files.h"
#include "trainers/distributed.h"
#include "tiny_run.h"

using namespace cdas;
using test_util::TinyRun;
namespace fs = std::filesystem;

namespace {

// A port of its own per test process, away from torchrun's default.
int test_port(int k) { return 20000 + static_cast<int>(::getpid() % 15000) * 2 + k; }

std::string rank_env(int rank, int world, int port) {
  return "RANK=" + std::to_string(rank) + " WORLD_SIZE=" + std::to_string(world) + " LOCAL_RANK=" + std::to_string(rank) +
         " MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(port) + " ";
}

int exit_status(int rc) { return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1; }

// Debian's torchrun (python3-torch) and Open MPI's mpirun (openmpi-bin), which install-deps.sh installs.
bool have_torchrun() { return std::system("/usr/bin/python3 -c 'import torch.distributed.run' > /dev/null 2>&1") == 0; }
bool have_mpirun() { return std::system("command -v mpirun > /dev/null 2>&1") == 0; }
std::string torchrun(int port, const fs::path& logs) {
  return "/usr/bin/python3 -m torch.distributed.run --nproc_per_node=2 --master_port=" + std::to_string(port) +
         " --max_restarts=0 --redirects 1 --tee 1 --log_dir " + logs.string() + " --no_python ";
}

void expect_close(const PlanModel& a, const PlanModel& b, double rel) {
  auto pa = a.module->named_parameters(true), pb = b.module->named_parameters(true);
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& p : pa) {
    const auto& x = p.value();
    const auto& y = pb[p.key()];
    const double scale = std::max(1e-3, x.abs().max().item<double>());
    EXPECT_LE((x - y).abs().max().item<double>(), rel * scale) << p.key();
  }
}

}  // namespace

TEST(Distributed, EnvironmentOfEachLauncher) {
  ::unsetenv("RANK");
  ::unsetenv("WORLD_SIZE");
  ::unsetenv("SLURM_NTASKS");
  ::unsetenv("SLURM_PROCID");
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("OMPI_COMM_WORLD_RANK");
  EXPECT_EQ(DistributedEnv::from_environment().world, 1);
  ::setenv("SLURM_NTASKS", "4", 1);
  ::setenv("SLURM_PROCID", "3", 1);
  DistributedEnv e = DistributedEnv::from_environment();
  EXPECT_EQ(e.launcher, "slurm");
  EXPECT_EQ(e.world, 4);
  EXPECT_EQ(e.rank, 3);
  ::setenv("SLURM_PROCID", "4", 1);  // past the world
  try {
    DistributedEnv::from_environment();
    FAIL() << "rank 4 of 4 accepted";
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("SLURM_PROCID='4'"), std::string::npos) << err.what();
  }
  ::unsetenv("SLURM_NTASKS");
  ::unsetenv("SLURM_PROCID");
  ::setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  ::setenv("OMPI_COMM_WORLD_RANK", "1", 1);
  e = DistributedEnv::from_environment();
  EXPECT_EQ(e.launcher, "openmpi");
  EXPECT_EQ(e.rank, 1);
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("OMPI_COMM_WORLD_RANK");
}

TEST(Distributed, TorchrunsAgentStoreIsJoinedAsAClientUnderItsAttemptPrefix) {
  ::setenv("RANK", "0", 1);
  ::setenv("WORLD_SIZE", "2", 1);
  ::unsetenv("TORCHELASTIC_USE_AGENT_STORE");
  EXPECT_FALSE(DistributedEnv::from_environment().agent_store);
  ::setenv("TORCHELASTIC_USE_AGENT_STORE", "True", 1);
  ::setenv("TORCHELASTIC_RESTART_COUNT", "3", 1);
  const DistributedEnv e = DistributedEnv::from_environment();
  EXPECT_TRUE(e.agent_store);
  EXPECT_EQ(e.store_prefix, "/worker/attempt_3");
  ::unsetenv("TORCHELASTIC_RESTART_COUNT");
  EXPECT_THROW(DistributedEnv::from_environment(), ConfigError);
  ::unsetenv("TORCHELASTIC_USE_AGENT_STORE");
  ::unsetenv("RANK");
  ::unsetenv("WORLD_SIZE");
}

#ifdef CDAS_BIN
namespace {

// A tiny ρθ run trained by one process, then by two ranks that `launch` starts with the command
// it is given (which writes into two/; the shell's redirect takes the output of the last command
// the launch line runs): the two give the same weights, and only rank 0 wrote the metrics.
void expect_two_ranks_train_what_one_trains(const std::string& name,
                                            const std::function<std::string(const std::string&, const fs::path&)>& launch) {
  TinyRun run(name, "trajectory");
  run.config.train.steps = 8;
  run.config.train.batch = 16;
  run.config.train.val_every = 4;
  run.config.train.checkpoint_every = 4;
  run.config.train.dist_timeout_s = 60;
  const fs::path cfg = run.dir / "train.yaml";
  write_file_atomic(cfg.string(), run.config.to_yaml());
  const std::string train = std::string(CDAS_BIN) + " train -q --config " + cfg.string() + " --set train.out=";
  const fs::path one_log = run.dir / "one.log", two_log = run.dir / "two.log";
  const std::string one = train + (run.dir / "one").string() + " > " + one_log.string() + " 2>&1";
  ASSERT_EQ(exit_status(std::system(one.c_str())), 0) << read_file(one_log.string());
  const std::string two = launch(train + (run.dir / "two").string(), run.dir) + " > " + two_log.string() + " 2>&1";
  ASSERT_EQ(exit_status(std::system(two.c_str())), 0) << read_file(two_log.string());
  expect_close(load_model((run.dir / "one").string(), "trajectory"), load_model((run.dir / "two").string(), "trajectory"),
               1e-5);
  const std::string metrics = read_file((run.dir / "two/metrics.jsonl").string());
  EXPECT_NE(metrics.find("\"world\":2"), std::string::npos) << metrics;
}

// A run long enough to be killed mid-way (a checkpoint every 20 steps, a 10 s timeout for the
// survivors); returns the config file it wrote.
fs::path write_run_to_kill(TinyRun& run) {
  run.config.train.steps = 200000;
  run.config.train.checkpoint_every = 20;
  run.config.train.val_every = 100000;
  run.config.train.log_every = 100000;
  run.config.train.dist_timeout_s = 10;
  const fs::path cfg = run.dir / "train.yaml";
  write_file_atomic(cfg.string(), run.config.to_yaml());
  return cfg;
}

}  // namespace

// Two ranks started by hand with torchrun's variables.
TEST(Distributed, TwoRanksTrainWhatOneProcessTrains) {
  const int port = test_port(0);
  expect_two_ranks_train_what_one_trains("dist", [port](const std::string& train, const fs::path& dir) {
    return "(" + rank_env(1, 2, port) + train + " > " + (dir / "r1.log").string() + " 2>&1 &) ; " + rank_env(0, 2, port) +
           train;
  });
}

// Under the real torchrun the agent hosts the store on MASTER_PORT (TORCHELASTIC_USE_AGENT_STORE);
// the ranks connect to it as clients and train what one process trains.
TEST(Distributed, TorchrunTrainsWhatOneProcessTrains) {
  if (!have_torchrun()) GTEST_SKIP() << "no torch.distributed.run for /usr/bin/python3 (python3-torch)";
  expect_two_ranks_train_what_one_trains("dist_torchrun", [](const std::string& train, const fs::path& dir) {
    return torchrun(test_port(3), dir / "tr") + train;
  });
}

// Open MPI's mpirun gives the rank and world; the rendezvous is at MASTER_ADDR:MASTER_PORT.
TEST(Distributed, MpirunTrainsWhatOneProcessTrains) {
  if (!have_mpirun()) GTEST_SKIP() << "no mpirun (openmpi-bin)";
  expect_two_ranks_train_what_one_trains("dist_mpirun", [](const std::string& train, const fs::path&) {
    return "mpirun --allow-run-as-root --oversubscribe -np 2 -x MASTER_ADDR=127.0.0.1 -x MASTER_PORT=" +
           std::to_string(test_port(6)) + " " + train;
  });
}

// A worker's error reaches torchrun through TORCHELASTIC_ERROR_FILE: torchrun names it as the root cause.
TEST(Distributed, TorchrunReportsTheWorkersError) {
  if (!have_torchrun()) GTEST_SKIP() << "no torch.distributed.run for /usr/bin/python3 (python3-torch)";
  TinyRun run("dist_torchrun_err", "distance");
  const fs::path cfg = run.dir / "train.yaml";
  write_file_atomic(cfg.string(), run.config.to_yaml());
  const std::string cmd = torchrun(test_port(4), run.dir / "tr") + CDAS_BIN + " train -q --config " + cfg.string() +
                          " --set train.data=" + (run.dir / "no_such_episodes.h5").string() + " > " +
                          (run.dir / "tr.log").string() + " 2>&1";
  EXPECT_NE(exit_status(std::system(cmd.c_str())), 0);
  const std::string log = read_file((run.dir / "tr.log").string());
  const auto root = log.find("Root Cause");
  ASSERT_NE(root, std::string::npos) << log;
  EXPECT_NE(log.find("no_such_episodes.h5", root), std::string::npos) << log;
  EXPECT_EQ(log.find("error_file: <N/A>", root), std::string::npos) << log;  // torchrun read the error file
}

// A rank killed under torchrun fails the job within the timeout, and torchrun names the rank.
TEST(Distributed, TorchrunNamesAKilledRank) {
  if (!have_torchrun()) GTEST_SKIP() << "no torch.distributed.run for /usr/bin/python3 (python3-torch)";
  TinyRun run("dist_torchrun_kill", "distance");
  const fs::path cfg = write_run_to_kill(run);
  // Rank 1 kills itself (SIGKILL) once the first checkpoint is in place.
  const fs::path worker = run.dir / "worker.sh";
  {
    std::ofstream w(worker);
    w << "#!/bin/sh\n"
      << std::string(CDAS_BIN) << " train -q --config " << cfg.string() << " &\npid=$!\n"
      << "if [ \"$RANK\" = 1 ]; then for i in $(seq 3000); do [ -f " << run.config.train.out
      << "/checkpoint.pt ] && break; sleep 0.1; done; kill -9 $pid; kill -9 $$; fi\nwait $pid\n";
  }
  fs::permissions(worker, fs::perms::owner_all);
  const auto start = std::chrono::steady_clock::now();
  const std::string cmd = torchrun(test_port(5), run.dir / "tr") + worker.string() + " > " + (run.dir / "tr.log").string() + " 2>&1";
  EXPECT_NE(exit_status(std::system(cmd.c_str())), 0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string log = read_file((run.dir / "tr.log").string());
  EXPECT_LT(took, 120) << log;
  // torchrun's summary lists rank 1 as killed, whichever rank it saw fail first.
  const auto failures = log.find("Failures:");
  ASSERT_NE(failures, std::string::npos) << log;
  const auto rank1 = log.find("rank      : 1 (local_rank: 1)", failures);
  ASSERT_NE(rank1, std::string::npos) << log;
  EXPECT_NE(log.find("SIGKILL", rank1), std::string::npos) << log;
}

TEST(Distributed, AKilledRankStopsTheOtherAndTheCheckpointResumes) {
  TinyRun run("dist_kill", "distance");
  const fs::path cfg = write_run_to_kill(run);
  const std::string bin = CDAS_BIN;
  const int port = test_port(1);
  const std::string train = bin + " train -q --config " + cfg.string();
  // Rank 1 is killed (SIGKILL) once the first checkpoint is in place, however slow the machine;
  // rank 0 must then stop on its own within the timeout.
  const std::string ckpt = run.config.train.out + "/checkpoint.pt";
  const std::string pid = (run.dir / "r1.pid").string(), killed = (run.dir / "killed_at").string();
  const std::string cmd = "(" + rank_env(1, 2, port) + "exec " + train + " > " + (run.dir / "r1.log").string() +
                          " 2>&1 & echo $! > " + pid + ") ; (for i in $(seq 3000); do [ -f " + ckpt +
                          " ] && break; sleep 0.1; done; kill -9 $(cat " + pid + "); date +%s.%N > " + killed +
                          ") & " + rank_env(0, 2, port) + train + " > " + (run.dir / "r0.log").string() + " 2>&1";
  const int rc = exit_status(std::system(cmd.c_str()));
  const double end = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::string log = read_file((run.dir / "r0.log").string());
  EXPECT_NE(rc, 0) << log;
  ASSERT_TRUE(fs::exists(killed)) << log;
  EXPECT_LT(end - std::stod(read_file(killed)), 10 + 20) << log;  // train.dist_timeout_s = 10
  EXPECT_NE(log.find("rank 0 of 2 at 127.0.0.1:" + std::to_string(port)), std::string::npos) << log;
  // The last complete checkpoint resumes, on one process, with the same global batch.
  ASSERT_TRUE(fs::exists(ckpt)) << log;
  const std::int64_t saved = read_checkpoint_meta(ckpt).step;
  EXPECT_GE(saved, 20);
  const std::string resume = bin + " train --resume --config " + cfg.string() + " --stop-after " +
                             std::to_string(saved + 20) + " > " + (run.dir / "resume.log").string() + " 2>&1";
  ASSERT_EQ(exit_status(std::system(resume.c_str())), 0) << read_file((run.dir / "resume.log").string());
  EXPECT_NE(read_file((run.dir / "resume.log").string()).find("trained by 2 process(es), it continues on 1"),
            std::string::npos)
      << read_file((run.dir / "resume.log").string());
  EXPECT_EQ(read_checkpoint_meta(ckpt).step, saved + 20);
  for (const auto& e : fs::directory_iterator(run.config.train.out))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Distributed, AMissingRankIsReportedWithinTheTimeout) {
  TinyRun run("dist_missing", "distance");
  run.config.train.steps = 5;
  run.config.train.dist_timeout_s = 3;
  const fs::path cfg = run.dir / "train.yaml";
  write_file_atomic(cfg.string(), run.config.to_yaml());
  // WORLD_SIZE says 2, only rank 0 starts.
  const std::string cmd = rank_env(0, 2, test_port(2)) + std::string(CDAS_BIN) + " train -q --config " + cfg.string() +
                          " > " + (run.dir / "r0.log").string() + " 2>&1";
  EXPECT_NE(exit_status(std::system(cmd.c_str())), 0);
  const std::string log = read_file((run.dir / "r0.log").string());
  EXPECT_NE(log.find("WORLD_SIZE = 2"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(run.config.train.out + "/checkpoint.pt"));
}
#endif
