// `semanticmesh run --mpi` under mpirun (compiled with SEMANTICMESH_MPI): every rank reads
// the inputs and computes the same block partition; rank 0 hands out blocks one at a time
// to whichever rank asks (its own worker thread included), each block runs the ordinary
// flow graph with the rank's --threads into OUT/parts/block-<b>/ (a shard b/B with its
// shard.json), and rank 0 merges the parts into OUT once every block has reported.
//
// Only the main thread of a process calls MPI (MPI_THREAD_FUNNELED): on rank 0 it serves
// requests while a std::thread works through blocks. Waits poll every few milliseconds
// rather than spin, so a rank waiting for work or for the others leaves its cores to them.
// A rank that dies: Open MPI's mpirun then ends the whole job (its message names the rank);
// with MPI_ERRORS_RETURN a failed receive or send is reported by rank 0, which stops
// handing out work to the others and does the rest of the blocks itself; blocks that
// never reported are named, nothing is merged, and the same command with --resume redoes
// only them (finished parts are kept; an interrupted part resumes from its journal).

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "out_lock.hpp"
#include "parts.hpp"
#include "run_job.hpp"
#include "semanticmesh/io/durable_file.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// A block's result as the ranks tell each other.
constexpr int kBlockComplete = 0, kBlockIncomplete = 1;

// What an MPI rank other than 0 returns: rank 0 sums the run up.
JobSummary worker_end(bool ok) {
  JobSummary s = stopped(ok ? JobStatus::Complete : JobStatus::NotRun);
  s.final = false;
  return s;
}

// worker -> 0: {block finished or -1, its exit status} asks for the next block;
// {kAlive, block} says the worker is still on it (no answer).
constexpr int kTagRequest = 1;
constexpr int kTagBlock = 2;  // 0 -> worker: the next block, or -1: no more
constexpr int64_t kAlive = -2;

class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    ok_ = MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) == MPI_SUCCESS;
    if (!ok_) return;
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() {
    if (ok_) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool ok() const { return ok_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool ok_ = false;
  int rank_ = 0, size_ = 1;
};

std::string mpi_error(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  return std::string(text, static_cast<size_t>(length));
}

// Waits for `request` without spinning a core.
int wait(MPI_Request& request, MPI_Status& status) {
  for (;;) {
    int done = 0;
    const int rc = MPI_Test(&request, &done, &status);
    if (rc != MPI_SUCCESS || done) return rc;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

fs::path part_dir(const fs::path& out, size_t block) {
  std::string name = "block-";
  name += std::to_string(block);
  return out / "parts" / name;
}

// A part that finished complete, of these inputs and this partition: kept on --resume.
bool part_finished(const fs::path& dir, const ordered_json& inputs, const BlockPartition& p,
                   size_t block) {
  std::vector<std::string> problems;  // any: the block runs again
  const std::optional<Shard> s = read_shard_manifest(dir, problems);
  if (!s) return false;
  const ordered_json& m = s->manifest;
  return m.value("complete", false) && m.value("inputs", ordered_json()) == inputs &&
         m.value("block_tiles", size_t{0}) == p.block_tiles && s->index == block &&
         m["shard"]["count"].get<size_t>() == p.blocks;
}

// One block, as shard b/B, into its part folder.
int run_block(const DistrictInputs& in, const RunOptions& o, const BlockPartition& p,
              size_t block) {
  RunOptions po = o;
  po.out = part_dir(o.out, block).string();
  po.events.on_progress = nullptr;  // the blocks' own: rank 0 says which are done
  po.mpi = false;
  po.shard = ShardSpec{block, p.blocks};
  const Part part = make_part(p, *po.shard);
  return run_part(in, po, &part, Clock::now()).status == JobStatus::Complete ? kBlockComplete
                                                                             : kBlockIncomplete;
}

JobSummary work(const MpiSession& mpi, const DistrictInputs& in, const RunOptions& o,
                const BlockPartition& p) {
  int64_t report[2] = {-1, 0};
  const auto beat = std::chrono::duration<double>(o.mpi_timeout / 10);
  for (;;) {
    int rc = MPI_Send(report, 2, MPI_INT64_T, 0, kTagRequest, MPI_COMM_WORLD);
    int64_t block = -1;
    if (rc == MPI_SUCCESS) {
      MPI_Request request;
      MPI_Status status;
      rc = MPI_Irecv(&block, 1, MPI_INT64_T, 0, kTagBlock, MPI_COMM_WORLD, &request);
      if (rc == MPI_SUCCESS) rc = wait(request, status);
    }
    if (rc != MPI_SUCCESS) {
      o.events.error("",
                     "mpi rank " + std::to_string(mpi.rank()) + ": lost rank 0: " + mpi_error(rc));
      return worker_end(false);
    }
    if (block < 0) return worker_end(true);
    // The block in a thread of its own; this one, the only one that calls MPI, tells rank 0
    // now and then that the rank is alive.
    std::atomic<bool> finished{false};
    int exit = kBlockComplete;
    std::thread worker([&] {
      exit = run_block(in, o, p, static_cast<size_t>(block));
      finished = true;
    });
    auto last = Clock::now();
    while (!finished) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (Clock::now() - last < beat) continue;
      const int64_t alive[2] = {kAlive, block};
      MPI_Send(alive, 2, MPI_INT64_T, 0, kTagRequest, MPI_COMM_WORLD);
      last = Clock::now();
    }
    worker.join();
    report[0] = block;
    report[1] = exit;
  }
}

// Rank 0: hands out the blocks (to its own worker thread too), keeps their results, and
// merges the parts once every block has one.
class Coordinator {
 public:
  Coordinator(const MpiSession& mpi, const DistrictInputs& in, const RunOptions& o,
              const BlockPartition& p)
      : mpi_(mpi), in_(in), o_(o), p_(p), status_(p.blocks, -1), owner_(p.blocks, -1) {}

  JobSummary run(Clock::time_point start) {
    plan();
    // Rank 0 works too, in a thread of its own: this one answers the other ranks.
    std::thread local([this] {
      for (int64_t b; (b = take(0)) >= 0;)
        done(static_cast<size_t>(b), run_block(in_, o_, p_, static_cast<size_t>(b)), 0);
    });
    serve_other_ranks();
    local.join();
    if (!every_block_done()) return stopped(JobStatus::Incomplete);
    std::vector<fs::path> parts;
    for (size_t b = 0; b < p_.blocks; ++b)
      parts.push_back(part_dir(o_.out, b));
    // Rank 0 holds OUT's lock since it took the folder (run_mpi_job).
    return merge_parts(parts, fs::path(o_.out), o_.events, start, "mpi run", /*take_lock=*/false);
  }

 private:
  // The blocks to run: all, or with --resume those without a finished part.
  void plan() {
    const ordered_json inputs = inputs_json(o_);
    for (size_t b = 0; b < p_.blocks; ++b) {
      if (o_.resume && part_finished(part_dir(o_.out, b), inputs, p_, b))
        status_[b] = kBlockComplete;
      else
        todo_.push_back(b);
    }
    std::string line = "mpi: " + std::to_string(p_.blocks) + " blocks of " +
                       std::to_string(p_.block_tiles) + " tiles on " + std::to_string(mpi_.size()) +
                       " ranks";
    if (todo_.size() < p_.blocks)
      line += "; " + std::to_string(p_.blocks - todo_.size()) + " kept from before";
    o_.events.note(line);
  }

  int64_t take(int rank) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (next_ == todo_.size()) return -1;
    const size_t b = todo_[next_++];
    owner_[b] = rank;
    return static_cast<int64_t>(b);
  }

  void done(size_t b, int exit, int rank) {
    std::lock_guard<std::mutex> lock(mutex_);
    status_[b] = exit;
    o_.events.note("mpi: block " + std::to_string(b) + "/" + std::to_string(p_.blocks) +
                   " done on rank " + std::to_string(rank) +
                   (exit == kBlockComplete ? "" : " (INCOMPLETE)"));
  }

  // The other ranks: each asks for blocks until none are left, and says it is alive while
  // on one. A rank silent for --mpi-timeout seconds is taken for dead (mpirun without
  // recovery ends the whole job before that); it gets nothing more, and if it comes back
  // it is told to stop.
  void serve_other_ranks() {
    const int ranks = mpi_.size();
    std::vector<char> active(ranks, 1);
    std::vector<Clock::time_point> heard(ranks, Clock::now());
    int waiting_for = ranks - 1;
    int64_t msg[2] = {-1, 0};
    MPI_Request request;
    int rc = MPI_SUCCESS;
    if (waiting_for > 0)
      rc = MPI_Irecv(msg, 2, MPI_INT64_T, MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &request);
    while (waiting_for > 0 && rc == MPI_SUCCESS) {
      int arrived = 0;
      MPI_Status st;
      rc = MPI_Test(&request, &arrived, &st);
      if (rc != MPI_SUCCESS) break;
      if (!arrived) {
        waiting_for -= drop_silent_ranks(active, heard);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      const int rank = st.MPI_SOURCE;
      heard[rank] = Clock::now();
      const int64_t finished = msg[0], exit = msg[1];
      rc = MPI_Irecv(msg, 2, MPI_INT64_T, MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &request);
      if (finished == kAlive) continue;
      if (finished >= 0 && static_cast<size_t>(finished) < p_.blocks)
        done(static_cast<size_t>(finished), static_cast<int>(exit), rank);
      const int64_t b = active[rank] ? take(rank) : -1;
      const int sent = MPI_Send(&b, 1, MPI_INT64_T, rank, kTagBlock, MPI_COMM_WORLD);
      if (sent != MPI_SUCCESS)
        o_.events.error(
            "", "mpi: rank " + std::to_string(rank) + " cannot be reached: " + mpi_error(sent));
      if (active[rank] && (b < 0 || sent != MPI_SUCCESS)) {
        active[rank] = 0;
        --waiting_for;
      }
    }
    if (rc != MPI_SUCCESS) {
      o_.events.error("", "mpi: receiving from the other ranks failed (" + mpi_error(rc) +
                              "); rank 0 does the blocks left alone");
    }
    if (waiting_for == 0 && ranks > 1 && rc == MPI_SUCCESS) {
      MPI_Cancel(&request);  // the receive posted for a message that will not come
      MPI_Request_free(&request);
    }
  }

  // The active ranks silent for --mpi-timeout, now inactive (said); how many.
  int drop_silent_ranks(std::vector<char>& active, const std::vector<Clock::time_point>& heard) {
    int dropped = 0;
    for (size_t r = 1; r < active.size(); ++r) {
      if (!active[r] ||
          std::chrono::duration<double>(Clock::now() - heard[r]).count() < o_.mpi_timeout)
        continue;
      active[r] = 0;
      ++dropped;
      std::ostringstream why;
      why << "mpi: rank " << r << " has said nothing for " << o_.mpi_timeout
          << " s: taken for dead";
      o_.events.error("", why.str());
    }
    return dropped;
  }

  // Every block has a result; else each without one is named.
  bool every_block_done() const {
    bool all = true;
    for (size_t b = 0; b < p_.blocks; ++b) {
      if (status_[b] >= 0) continue;
      all = false;
      o_.events.error("", "mpi: block " + std::to_string(b) + " has no result: rank " +
                              std::to_string(owner_[b]) +
                              " stopped before reporting it; run the same command with "
                              "--resume to redo it (finished blocks are kept)");
    }
    return all;
  }

  const MpiSession& mpi_;
  const DistrictInputs& in_;
  const RunOptions& o_;
  const BlockPartition& p_;
  std::mutex mutex_;  // guards what follows
  std::vector<size_t> todo_;
  size_t next_ = 0;
  std::vector<int> status_, owner_;  // per block; status -1: no result yet
};

// Rank 0's hold on OUT: created, locked against other runs, and (without --resume) not
// holding an earlier run. 1 when the run may go on; 0 after saying why not.
int take_out(const fs::path& out, bool resume, std::optional<OutLock>& lock,
             const JobEvents& events) {
  Diagnostics refused;
  std::optional<OutLock> taken = OutLock::take(out, refused);
  if (!taken) {
    events.say(refused);
    return 0;
  }
  lock.emplace(std::move(*taken));
  if (!resume && (fs::exists(out / "journal.jsonl") || fs::exists(out / "parts"))) {
    events.error(out.string(),
                 "the output folder holds an earlier run; add --resume to finish it, or "
                 "choose a new --out");
    return 0;
  }
  const Diagnostics d = io::create_folders(out / "parts");
  events.say(d);
  return d.has_errors() ? 0 : 1;
}

}  // namespace

JobSummary run_mpi_job(const RunOptions& o) {
  const auto start = Clock::now();
  MpiSession mpi;
  if (!mpi.ok()) {
    o.events.error("", "--mpi: MPI could not start (run under mpirun)");
    return stopped(JobStatus::NotRun);
  }
  // Rank 0 takes the output folder (one run at a time, as `run` does) and checks it before
  // any rank writes into it; the lock is held until rank 0 ends. The parts' runs in
  // OUT/parts/block-<b>/ take no lock of their own: rank 0 hands each block out once.
  const fs::path out(o.out);
  std::optional<OutLock> lock;
  int go = mpi.rank() == 0 ? take_out(out, o.resume, lock, o.events) : 1;
  if (MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD) != MPI_SUCCESS || !go)
    return stopped(JobStatus::NotRun);

  DistrictInputs in;
  const int ready = prepare_inputs(in, o, mpi.rank() == 0) ? 1 : 0;
  int all_ready = 0;
  if (MPI_Allreduce(&ready, &all_ready, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD) != MPI_SUCCESS ||
      !all_ready) {
    if (mpi.rank() == 0 && ready)
      o.events.error("", "mpi: another rank could not read the inputs (its messages above)");
    return stopped(JobStatus::NotRun);
  }
  const BlockPartition partition = make_partition(in, o);
  // Every rank must see the same district (the same files on every node).
  const int64_t blocks = static_cast<int64_t>(partition.blocks);
  int64_t lowest = 0, highest = 0;
  MPI_Allreduce(&blocks, &lowest, 1, MPI_INT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&blocks, &highest, 1, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD);
  if (lowest != highest) {
    if (mpi.rank() == 0)
      o.events.error("", "mpi: the ranks see different tile sets (" + std::to_string(lowest) +
                             " to " + std::to_string(highest) +
                             " blocks); every node needs the same input files");
    return stopped(JobStatus::NotRun);
  }
  if (mpi.rank() != 0) return work(mpi, in, o, partition);
  Coordinator coordinator(mpi, in, o, partition);
  return coordinator.run(start);
}

}  // namespace semanticmesh::pipeline
