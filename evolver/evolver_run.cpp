#include "evolver/evolver_run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <sys/resource.h>

#include "core/archive/archive_file.h"
#include "evolver/batch_stream.h"
#include "evolver/byte_buffer.h"

namespace evoloco {

namespace {
constexpr const char* kMagic = "EVOLOCO-CHECKPOINT 2";
constexpr const char* kMagicV1 = "EVOLOCO-CHECKPOINT 1";

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU s of this process so far, all threads (user + system).
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

uint64_t text_hash(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return h;
}

void put_candidates(ByteWriter& w, const std::vector<Candidate>& cs) {
  w.put(static_cast<int32_t>(cs.size()));
  for (const auto& c : cs) {
    w.put(c.index);
    w.put(c.eval);
    w.put_floats(c.genome);
  }
}

std::vector<Candidate> get_candidates(ByteReader& r, int num_params, int batch) {
  const auto n = r.get<int32_t>();
  if (n < 0 || n > batch) throw std::runtime_error("evolver: bad candidate count");
  std::vector<Candidate> cs(static_cast<size_t>(n));
  for (auto& c : cs) {
    c.index = r.get<int32_t>();
    if (c.index < 0 || c.index >= batch) throw std::runtime_error("evolver: bad candidate index");
    c.eval = r.get<Evaluation>();
    c.genome.resize(static_cast<size_t>(num_params));
    r.get_floats(c.genome);
  }
  return cs;
}

// A cell's full content, so a replica becomes byte-identical to the root's archive.
void put_cell(ByteWriter& w, int index, const Elite& e) {
  w.put(static_cast<int32_t>(index));
  w.put(e.fitness);
  w.put(e.heading);
  w.put(e.final_x);
  w.put(e.final_y);
  w.put(e.final_yaw);
  w.put_floats(e.params);
}

void get_cells(ByteReader& r, MapElites& me) {
  const auto n = r.get<int32_t>();
  if (n < 0 || n > me.settings().num_cells) throw std::runtime_error("evolver: bad cell count");
  for (int k = 0; k < n; ++k) {
    const auto i = r.get<int32_t>();
    if (i < 0 || i >= me.settings().num_cells) throw std::runtime_error("evolver: bad cell index");
    Elite& e = me.mutable_cells()[static_cast<size_t>(i)];
    e.filled = true;
    e.fitness = r.get<double>();
    e.heading = r.get<double>();
    e.final_x = r.get<double>();
    e.final_y = r.get<double>();
    e.final_yaw = r.get<double>();
    e.params.resize(static_cast<size_t>(me.num_params()));
    r.get_floats(e.params);
  }
}

// Of the candidates that land (by the evaluator's result) in one cell, only the best (the first
// on a tie) is verified and inserted: the others would lose to it by that result anyway. Keeps
// index order.
void select_best_per_cell(std::vector<Candidate>& cs) {
  std::vector<const Candidate*> best;
  for (const auto& c : cs) {
    const auto cell = static_cast<size_t>(c.eval.cell);
    if (best.size() <= cell) best.resize(cell + 1, nullptr);
    if (!best[cell] || c.eval.fitness > best[cell]->eval.fitness) best[cell] = &c;
  }
  std::vector<Candidate> kept;
  for (const auto& c : cs) {
    if (best[static_cast<size_t>(c.eval.cell)] == &c) kept.push_back(c);
  }
  cs = std::move(kept);
}

std::vector<char> encode_cells(const MapElites& me, const std::vector<int>& cells) {
  ByteWriter w;
  w.put(static_cast<int32_t>(cells.size()));
  for (int c : cells) put_cell(w, c, me.cells()[static_cast<size_t>(c)]);
  return std::move(w.bytes());
}
}  // namespace

void EvolverRun::share(int batch, int r, int n, int& first, int& count) {
  const int64_t b = batch;
  first = static_cast<int>(b * r / n);
  count = static_cast<int>(b * (r + 1) / n) - first;
}

EvolverRun::EvolverRun(MapElites& me, BatchEvaluator& evaluator, const RunOptions& options,
                       Ranks* ranks)
    : me_(me), eval_(evaluator), ranks_(ranks), opt_(options) {
  if (eval_.num_params() != me_.num_params()) {
    throw std::invalid_argument("evolver: evaluator and archive disagree on the parameter count");
  }
  const bool root = !ranks_ || ranks_->is_root();
  if (root && opt_.resume && !opt_.checkpoint.empty()) resumed_ = load_checkpoint();
}

// Text header (one "key value" per line), the LCM-encoded archive_t of the cells, then the
// candidates of the last evaluated batch, not yet inserted (the pipeline's state).
void EvolverRun::save_checkpoint() const {
  if (opt_.checkpoint.empty()) return;
  // The cells travel as an archive_t whose nominal shape I-1-1 has P = (I + 1) + 2 parameters.
  ArchiveInfo info;
  info.num_inputs = me_.num_params() - 3;
  info.num_hidden = 1;
  info.num_outputs = 1;
  info.seed = static_cast<int64_t>(opt_.seed);
  const auto bytes = encode_archive(to_archive(me_, info, 0, 0));
  ByteWriter pending;
  put_candidates(pending, pending_all_);
  std::ostringstream head;
  head.precision(17);
  head << kMagic << "\n"
       << "seed " << opt_.seed << "\n"
       << "config_hash " << text_hash(opt_.config_text) << "\n"
       << "generation " << c_.generation << "\n"
       << "evaluations " << c_.evaluations << "\n"
       << "steps " << c_.steps << "\n"
       << "invalid " << c_.invalid << "\n"
       << "wall_s " << c_.wall_s << "\n"
       << "full_coverage_s " << c_.full_coverage_s << "\n"
       << "full_coverage_evaluations " << c_.full_coverage_evaluations << "\n"
       << "archive_bytes " << bytes.size() << "\n"
       << "pending_bytes " << pending.bytes().size() << "\n";
  const auto tmp = opt_.checkpoint.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("evolver: cannot write checkpoint '" + tmp + "'");
    const std::string h = head.str();
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    out.write(pending.bytes().data(), static_cast<std::streamsize>(pending.bytes().size()));
    out.flush();
    if (!out) throw std::runtime_error("evolver: writing checkpoint '" + tmp + "' failed");
  }
  // rename() replaces the old checkpoint atomically: a run killed at any moment leaves the
  // previous or the new checkpoint, never a partial one.
  std::filesystem::rename(tmp, opt_.checkpoint);
}

Checkpoint read_checkpoint(std::istream& in, const std::string& source) {
  const std::string where = "checkpoint '" + source + "': ";
  std::string line;
  if (!std::getline(in, line) || (line != kMagic && line != kMagicV1)) {
    throw std::runtime_error(where + "not an evoloco checkpoint");
  }
  if (line == kMagicV1) {
    throw std::runtime_error(where +
                             "was written by an older evolver (format 1, no pipeline state): "
                             "start a new run in another --out");
  }
  Checkpoint ck;
  RunCounters& c = ck.counters;
  int64_t nbytes = -1, npending = -1;
  std::set<std::string> seen;
  for (int k = 0; k < 11; ++k) {
    std::string key;
    if (!(in >> key)) throw std::runtime_error(where + "truncated header");
    if (!seen.insert(key).second) throw std::runtime_error(where + "repeated key '" + key + "'");
    if (key == "seed")
      in >> ck.seed;
    else if (key == "config_hash")
      in >> ck.config_hash;
    else if (key == "generation")
      in >> c.generation;
    else if (key == "evaluations")
      in >> c.evaluations;
    else if (key == "steps")
      in >> c.steps;
    else if (key == "invalid")
      in >> c.invalid;
    else if (key == "wall_s")
      in >> c.wall_s;
    else if (key == "full_coverage_s")
      in >> c.full_coverage_s;
    else if (key == "full_coverage_evaluations")
      in >> c.full_coverage_evaluations;
    else if (key == "archive_bytes")
      in >> nbytes;
    else if (key == "pending_bytes")
      in >> npending;
    else
      throw std::runtime_error(where + "unknown header key '" + key + "'");
    if (!in) throw std::runtime_error(where + "bad value for '" + key + "'");
  }
  if (in.get() != '\n') throw std::runtime_error(where + "no newline after the header");
  // The sizes come from the file: check them against the bytes that are there before
  // allocating (a lying archive_bytes once asked for a terabyte; found while writing the fuzz
  // targets).
  const std::streampos body = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff left = in.tellg() - body;
  in.seekg(body);
  if (!in || body < 0 || nbytes < 0 || npending < 0 || nbytes > left || npending != left - nbytes) {
    throw std::runtime_error(where + "archive_bytes " + std::to_string(nbytes) +
                             " and pending_bytes " + std::to_string(npending) + " but " +
                             std::to_string(left) + " bytes follow the header");
  }
  std::vector<char> bytes(static_cast<size_t>(nbytes));
  in.read(bytes.data(), static_cast<std::streamsize>(nbytes));
  if (in.gcount() != nbytes) throw std::runtime_error(where + "truncated");
  ck.pending.resize(static_cast<size_t>(npending));
  in.read(ck.pending.data(), static_cast<std::streamsize>(npending));
  if (in.gcount() != npending) throw std::runtime_error(where + "truncated");
  ck.cells = decode_archive(bytes.data(), bytes.size(), source);
  return ck;
}

bool EvolverRun::load_checkpoint() {
  std::ifstream in(opt_.checkpoint, std::ios::binary);
  if (!in) return false;  // nothing to resume: a fresh run
  const std::string where = "checkpoint '" + opt_.checkpoint.string() + "': ";
  Checkpoint ck = read_checkpoint(in, opt_.checkpoint.string());
  if (ck.seed != opt_.seed) {
    throw std::runtime_error(where + "was written with seed " + std::to_string(ck.seed) +
                             ", this run has seed " + std::to_string(opt_.seed));
  }
  if (ck.config_hash != text_hash(opt_.config_text)) {
    throw std::runtime_error(where + "was written with a different configuration");
  }
  // The recorded counters; the session figures stay this process's.
  c_.generation = ck.counters.generation;
  c_.evaluations = ck.counters.evaluations;
  c_.steps = ck.counters.steps;
  c_.invalid = ck.counters.invalid;
  c_.wall_s = ck.counters.wall_s;
  c_.full_coverage_s = ck.counters.full_coverage_s;
  c_.full_coverage_evaluations = ck.counters.full_coverage_evaluations;
  from_archive(me_, ck.cells);
  ByteReader r(ck.pending, where + "pending candidates");
  pending_all_ = get_candidates(r, me_.num_params(), me_.settings().batch);
  if (!r.done()) throw std::runtime_error(where + "trailing bytes");
  return true;
}

int EvolverRun::insert_pending(Ranks& ranks) {
  const auto t0 = Clock::now();
  const size_t P = static_cast<size_t>(me_.num_params());
  // This rank's candidates, verified by the reference here (they are few: 0.2-0.3% of the
  // episodes once the archive has settled).
  std::vector<Evaluation> verified(pending_mine_.size());
  for (size_t k = 0; k < pending_mine_.size(); ++k) verified[k] = pending_mine_[k].eval;
  if (verifier_ && !pending_mine_.empty()) {
    std::vector<float> genomes(pending_mine_.size() * P);
    for (size_t k = 0; k < pending_mine_.size(); ++k) {
      std::copy(pending_mine_[k].genome.begin(), pending_mine_[k].genome.end(),
                genomes.begin() + static_cast<std::ptrdiff_t>(k * P));
    }
    verifier_->evaluate(genomes, verified);
  }
  ByteWriter w;
  w.put(static_cast<int32_t>(verified.size()));
  for (size_t k = 0; k < verified.size(); ++k) {
    w.put(pending_mine_[k].index);
    w.put(verified[k]);
  }
  pending_mine_.clear();
  c_.side_s += seconds_since(t0);
  auto all = ranks.gather(std::move(w.bytes()));
  const auto t1 = Clock::now();
  int changed = 0;
  std::vector<char> delta;
  if (ranks.is_root()) {
    // The shares are contiguous and in rank order, each rank's candidates in index order: the
    // concatenation is pending_all_ in its (index) order.
    std::vector<Evaluation> evals;
    std::vector<float> genomes;
    evals.reserve(pending_all_.size());
    genomes.reserve(pending_all_.size() * P);
    size_t next = 0;
    for (size_t r = 0; r < all.size(); ++r) {
      ByteReader rd(all[r], "verified results from rank " + std::to_string(r));
      const auto n = rd.get<int32_t>();
      for (int k = 0; k < n; ++k) {
        const auto index = rd.get<int32_t>();
        const auto e = rd.get<Evaluation>();
        if (next >= pending_all_.size() || pending_all_[next].index != index) {
          throw std::runtime_error("evolver: rank " + std::to_string(r) +
                                   " verified a genome that is not a candidate");
        }
        evals.push_back(e);
        genomes.insert(genomes.end(), pending_all_[next].genome.begin(),
                       pending_all_[next].genome.end());
        ++next;
      }
    }
    if (next != pending_all_.size()) {
      throw std::runtime_error("evolver: " + std::to_string(pending_all_.size() - next) +
                               " candidates were not verified");
    }
    if (verifier_) c_.verified += static_cast<int64_t>(evals.size());
    std::vector<int> cells;
    changed = me_.insert(genomes, evals, &cells);
    pending_all_.clear();
    if (ranks.size() > 1) delta = encode_cells(me_, cells);
  }
  c_.side_s += seconds_since(t1);
  if (ranks.size() > 1) {
    ranks.broadcast(delta);
    if (!ranks.is_root()) {
      ByteReader rd(delta, "archive change from rank 0");
      get_cells(rd, me_);
    }
  }
  return changed;
}

RunCounters EvolverRun::run(const AfterBatch& after_batch, const std::function<bool()>& stop) {
  LocalRanks local;
  Ranks& ranks = ranks_ ? *ranks_ : local;
  const bool root = ranks.is_root();
  const int N = ranks.size();
  // The session's start; moved forward by every pause, so wall_s leaves the pauses out.
  auto t0 = Clock::now();
  const double cpu0 = process_cpu_s();
  const int64_t steps0 = c_.steps;
  double paused_cpu_s = 0;
  const double wall0 = c_.wall_s;
  auto last_checkpoint = t0;
  const int B = me_.settings().batch;
  const size_t P = static_cast<size_t>(eval_.num_params());
  int first = 0, count = 0;
  share(B, ranks.rank(), N, first, count);
  c_.rank_evaluations.assign(static_cast<size_t>(N), 0);

  // The root's state (archive, generation, candidates not yet inserted) to every rank.
  if (N > 1) {
    ByteWriter w;
    if (root) {
      w.put(c_.generation);
      std::vector<int> filled;
      for (int c = 0; c < me_.settings().num_cells; ++c) {
        if (me_.cells()[static_cast<size_t>(c)].filled) filled.push_back(c);
      }
      w.put_bytes(encode_cells(me_, filled));
      put_candidates(w, pending_all_);
    }
    ranks.broadcast(w.bytes());
    if (!root) {
      ByteReader rd(w.bytes(), "start state from rank 0");
      c_.generation = rd.get<int64_t>();
      me_.mutable_cells().assign(static_cast<size_t>(me_.settings().num_cells), Elite{});
      get_cells(rd, me_);
      pending_all_ = get_candidates(rd, me_.num_params(), B);
    }
  }
  for (const auto& c : pending_all_) {
    if (c.index >= first && c.index < first + count) pending_mine_.push_back(c);
  }
  if (!root) pending_all_.clear();

  auto spent = [&] {
    if (opt_.budget_evals > 0 && c_.evaluations >= opt_.budget_evals) return true;
    if (opt_.budget_s > 0 && c_.wall_s >= opt_.budget_s) return true;
    return opt_.budget_evals <= 0 && opt_.budget_s <= 0;  // no budget: nothing to do
  };
  // The root decides whether another batch runs and which candidates of the last batch are
  // verified (their indices); every rank follows.
  auto agree_go = [&] {
    ByteWriter w;
    if (root) {
      w.put(static_cast<char>(!spent() && !(stop && stop()) ? 1 : 0));
      w.put(static_cast<int32_t>(pending_all_.size()));
      for (const auto& c : pending_all_) w.put(c.index);
    }
    if (N > 1) ranks.broadcast(w.bytes());
    ByteReader rd(w.bytes(), "go message from rank 0");
    const bool go = rd.get<char>() != 0;
    const auto n = rd.get<int32_t>();
    std::vector<int32_t> selected(static_cast<size_t>(std::max(0, n)));
    for (auto& i : selected) i = rd.get<int32_t>();
    std::erase_if(pending_mine_, [&](const Candidate& c) {
      return !std::binary_search(selected.begin(), selected.end(), c.index);
    });
    return go;
  };

  // The evaluator as a stream: batch g+1 is queued before batch g ends, so its lanes go on
  // into g+1 (a plain evaluator runs one batch after the other on a background thread).
  auto* own_stream = dynamic_cast<BatchStream*>(&eval_);
  std::unique_ptr<SerialBatchStream> serial;
  if (!own_stream) serial = std::make_unique<SerialBatchStream>(eval_);
  BatchStream& stream = own_stream ? *own_stream : *serial;
  std::vector<float> genomes[2];
  std::vector<Evaluation> evals[2];
  for (auto& e : evals) e.resize(static_cast<size_t>(count));
  // After the buffers, so it runs before they are freed: an exception leaves no thread writing
  // into them.
  CancelOnExit cancel_on_exit(stream);
  int64_t g = c_.generation;
  // Whether the evaluation budget lets batch h + 1 follow batch h (every batch is B episodes);
  // a wall-time budget or stop() can still end the run after h: the batch queued ahead is then
  // dropped (cancel).
  auto may_follow = [&](int64_t h) {
    return !(opt_.budget_evals > 0 && (h + 1) * B >= opt_.budget_evals);
  };
  auto queue = [&](int64_t h) {
    auto& gs = genomes[h & 1];
    const auto tm = Clock::now();
    me_.make_genomes(opt_.seed, h, first, count, gs);
    c_.side_s += seconds_since(tm);
    stream.submit(gs, evals[h & 1]);
  };
  // Whether the root pauses after batch h (set_pause): it reaches a multiple of pause_every_.
  auto pause_after = [&](int64_t h) {
    return root && pause_ && pause_every_ > 0 && (h + 1) * B / pause_every_ > h * B / pause_every_;
  };
  bool go = agree_go();
  if (go) queue(g);
  while (go) {
    // While batch g evaluates: generation g-1 is verified and inserted, and batch g+1 is made
    // from the archive without generation g (the one-generation lag of the rule in
    // evolver_run.h) and queued behind g. Before a pause nothing is queued ahead: batch g+1 is
    // then made after it, from the same archive (generation g is inserted only next round).
    const int changed = insert_pending(ranks);
    const bool pause_here = pause_after(g) && may_follow(g);  // not after the budget's last
    const bool queued_next = may_follow(g) && !pause_here;
    if (queued_next) queue(g + 1);
    const auto tw = Clock::now();
    c_.eval_s += stream.wait();
    c_.eval_wait_s += seconds_since(tw);
    const std::vector<float>& gs = genomes[g & 1];
    const std::vector<Evaluation>& es = evals[g & 1];

    // Candidates of batch g: those that would improve the archive they will be inserted into
    // (generations 0 .. g-1, which this rank's replica now is).
    ByteWriter w;
    int64_t steps = 0, invalid = 0;
    std::vector<Candidate> mine;
    for (int k = 0; k < count; ++k) {
      const Evaluation& e = es[static_cast<size_t>(k)];
      steps += e.steps;
      invalid += e.valid ? 0 : 1;
      if (!me_.improves(e)) continue;
      Candidate c;
      c.index = first + k;
      c.eval = e;
      c.genome.assign(gs.begin() + static_cast<std::ptrdiff_t>(k * P),
                      gs.begin() + static_cast<std::ptrdiff_t>((k + 1) * P));
      mine.push_back(std::move(c));
    }
    w.put(static_cast<int32_t>(count));
    w.put(steps);
    w.put(invalid);
    put_candidates(w, mine);
    pending_mine_ = std::move(mine);
    auto all = ranks.gather(std::move(w.bytes()));
    if (root) {
      pending_all_.clear();
      int64_t total = 0;
      for (size_t r = 0; r < all.size(); ++r) {
        ByteReader rd(all[r], "results from rank " + std::to_string(r));
        const auto n = rd.get<int32_t>();
        c_.rank_evaluations[r] += n;
        total += n;
        c_.steps += rd.get<int64_t>();
        c_.invalid += rd.get<int64_t>();
        auto cs = get_candidates(rd, me_.num_params(), B);
        for (auto& c : cs) pending_all_.push_back(std::move(c));
      }
      select_best_per_cell(pending_all_);
      if (total != B)
        throw std::runtime_error("evolver: the ranks evaluated " + std::to_string(total) + " of " +
                                 std::to_string(B) + " genomes");
      ++c_.generation;
      ++c_.session_batches;
      c_.evaluations += B;
      const auto now = Clock::now();
      c_.wall_s = wall0 + std::chrono::duration<double>(now - t0).count();
      c_.session_s = seconds_since(t0);
      if (c_.full_coverage_s < 0 && me_.coverage() == me_.settings().num_cells) {
        c_.full_coverage_s = c_.wall_s;
        c_.full_coverage_evaluations = c_.evaluations;
      }
      if (pause_here) {
        // The evaluator is idle (nothing was queued behind batch g).
        const auto tp = Clock::now();
        const double cp = process_cpu_s();
        pause_();
        paused_cpu_s += process_cpu_s() - cp;
        const auto paused = Clock::now() - tp;
        c_.paused_s += std::chrono::duration<double>(paused).count();
        ++c_.pauses;
        t0 += paused;
        last_checkpoint += paused;
      }
      c_.cpu_s = process_cpu_s() - cpu0 - paused_cpu_s;
      c_.session_steps = c_.steps - steps0;
      if (after_batch) after_batch(c_, changed);
      if (!opt_.checkpoint.empty() &&
          std::chrono::duration<double>(now - last_checkpoint).count() >=
              opt_.checkpoint_interval_s) {
        save_checkpoint();
        last_checkpoint = now;
      }
    }
    ++g;
    go = agree_go();
    if (go && !queued_next) queue(g);         // the budget said no, yet the root goes on: not ahead
    if (!go && queued_next) stream.cancel();  // the batch queued ahead is not part of the run
  }
  cancel_on_exit.release();
  // The pipeline's state: a resume continues exactly as this run would have.
  if (root) save_checkpoint();
  insert_pending(ranks);
  c_.wall_s = wall0 + seconds_since(t0);
  c_.session_s = seconds_since(t0);
  c_.cpu_s = process_cpu_s() - cpu0 - paused_cpu_s;
  c_.session_steps = c_.steps - steps0;
  return c_;
}

}  // namespace evoloco
