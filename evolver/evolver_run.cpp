#include "evolver/evolver_run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/archive/archive_file.h"

namespace evoloco {

namespace {
constexpr const char* kMagic = "EVOLOCO-CHECKPOINT 1";

uint64_t text_hash(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return h;
}
}  // namespace

EvolverRun::EvolverRun(MapElites& me, BatchEvaluator& evaluator, const RunOptions& options)
    : me_(me), eval_(evaluator), opt_(options) {
  if (eval_.num_params() != me_.num_params()) {
    throw std::invalid_argument("evolver: evaluator and archive disagree on the parameter count");
  }
  if (opt_.threads < 1) throw std::invalid_argument("evolver: threads must be >= 1");
  if (opt_.threads > 1) batch_pool_ = std::make_unique<WorkerPool>(opt_.threads - 1);
  if (opt_.resume && !opt_.checkpoint.empty()) resumed_ = load_checkpoint();
}

// Text header (one "key value" per line) then the LCM-encoded archive_t of the cells.
void EvolverRun::save_checkpoint() const {
  if (opt_.checkpoint.empty()) return;
  // The cells travel as an archive_t whose nominal shape I-1-1 has P = (I + 1) + 2 parameters.
  ArchiveInfo info;
  info.num_inputs = me_.num_params() - 3;
  info.num_hidden = 1;
  info.num_outputs = 1;
  info.seed = static_cast<int64_t>(opt_.seed);
  const auto bytes = encode_archive(to_archive(me_, info, 0, 0));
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
       << "archive_bytes " << bytes.size() << "\n";
  const auto tmp = opt_.checkpoint.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("evolver: cannot write checkpoint '" + tmp + "'");
    const std::string h = head.str();
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("evolver: writing checkpoint '" + tmp + "' failed");
  }
  std::filesystem::rename(tmp, opt_.checkpoint);
}

Checkpoint read_checkpoint(std::istream& in, const std::string& source) {
  const std::string where = "checkpoint '" + source + "': ";
  std::string line;
  if (!std::getline(in, line) || line != kMagic) {
    throw std::runtime_error(where + "not an evoloco checkpoint");
  }
  Checkpoint ck;
  RunCounters& c = ck.counters;
  int64_t nbytes = -1;
  std::set<std::string> seen;
  for (int k = 0; k < 10; ++k) {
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
    else
      throw std::runtime_error(where + "unknown header key '" + key + "'");
    if (!in) throw std::runtime_error(where + "bad value for '" + key + "'");
  }
  if (in.get() != '\n') throw std::runtime_error(where + "no newline after the header");
  // The size comes from the file: check it against the bytes that are there before allocating.
  const std::streampos body = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff left = in.tellg() - body;
  in.seekg(body);
  if (!in || body < 0 || nbytes != left) {
    throw std::runtime_error(where + "archive_bytes " + std::to_string(nbytes) + " but " +
                             std::to_string(left) + " bytes follow the header");
  }
  std::vector<char> bytes(static_cast<size_t>(nbytes));
  in.read(bytes.data(), static_cast<std::streamsize>(nbytes));
  if (in.gcount() != nbytes) throw std::runtime_error(where + "truncated");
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
  from_archive(me_, ck.cells);
  c_ = ck.counters;
  return true;
}

RunCounters EvolverRun::run(const AfterBatch& after_batch, const std::function<bool()>& stop) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const double wall0 = c_.wall_s;
  auto last_checkpoint = t0;
  const int B = me_.settings().batch;
  std::vector<float> genomes;
  std::vector<Evaluation> evals(B);
  std::vector<size_t> verify_index;
  std::vector<float> verify_genomes;
  std::vector<Evaluation> verify_evals;
  const size_t P = static_cast<size_t>(eval_.num_params());
  auto spent = [&] {
    if (opt_.budget_evals > 0 && c_.evaluations >= opt_.budget_evals) return true;
    if (opt_.budget_s > 0 && c_.wall_s >= opt_.budget_s) return true;
    return opt_.budget_evals <= 0 && opt_.budget_s <= 0;  // no budget: nothing to do
  };
  while (!spent() && !(stop && stop())) {
    me_.make_batch(opt_.seed, c_.generation, genomes, batch_pool_.get());
    eval_.evaluate(genomes, evals);
    if (verifier_) {
      verify_index.clear();
      for (size_t i = 0; i < evals.size(); ++i) {
        if (me_.improves(evals[i])) verify_index.push_back(i);
      }
      if (!verify_index.empty()) {
        verify_genomes.resize(verify_index.size() * P);
        verify_evals.resize(verify_index.size());
        for (size_t k = 0; k < verify_index.size(); ++k) {
          std::copy_n(genomes.begin() + static_cast<std::ptrdiff_t>(verify_index[k] * P), P,
                      verify_genomes.begin() + static_cast<std::ptrdiff_t>(k * P));
        }
        verifier_->evaluate(verify_genomes, verify_evals);
        for (size_t k = 0; k < verify_index.size(); ++k) evals[verify_index[k]] = verify_evals[k];
        c_.verified += static_cast<int64_t>(verify_index.size());
      }
    }
    const int changed = me_.insert(genomes, evals);
    ++c_.generation;
    c_.evaluations += B;
    for (const auto& e : evals) {
      c_.steps += e.steps;
      c_.invalid += e.valid ? 0 : 1;
    }
    const auto now = clock::now();
    c_.wall_s = wall0 + std::chrono::duration<double>(now - t0).count();
    if (c_.full_coverage_s < 0 && me_.coverage() == me_.settings().num_cells) {
      c_.full_coverage_s = c_.wall_s;
      c_.full_coverage_evaluations = c_.evaluations;
    }
    if (after_batch) after_batch(c_, changed);
    if (!opt_.checkpoint.empty() && std::chrono::duration<double>(now - last_checkpoint).count() >=
                                        opt_.checkpoint_interval_s) {
      save_checkpoint();
      last_checkpoint = now;
    }
  }
  save_checkpoint();
  return c_;
}

}  // namespace evoloco
