// The relmc result file (HDF5): writer with chunked, crash-tolerant appends and resume; reader for `relmc info`.
//
// Layout (schema version 2; docs/hdf5-schema.md is the full reference):
//   /                       attributes: schema_version, engine_version, engine_commit, creation_time (UTC ISO 8601),
//                           study_name, seed, status ("running" | "complete"), samples_total, samples_done,
//                           chunk_size, chunks_total, chunks_done, rules, models, n_trajectories,
//                           quantile_precision_bits, quantile_relative_accuracy, deputy_velocity
//   /study/text             the full study TOML, one fixed-length string (bytes of the UTF-8 text)
//   /constants/{mu,r_e,j2}  scalars with units; attribute preset
//   /truth                  attributes: integrator, accuracy, forces, epoch, rtol, rtol_chief (the truth as run)
//   /truth/<force>          attributes parameter_names, parameter_values (text): each force with all its parameters
//   /models/<model>         attributes: source, validity, option_names, option_values (the model as run)
//   /time/t                 [T] time grid, dimension scale; units "s" (or "orbit" for grids in chief orbits)
//   /sample_index           [N] uint64 0..N-1, dimension scale of every per-sample table
//   /samples                [N] compound sample_input_row: each sample's drawn inputs (chief, deputy, rho, period)
//   /sweep/points, /sweep/<key>  [G, S] uint64 coordinates of each sweep point, [n] values of each swept key
//   /progress/chunk_written [chunks] uint8, 1 once a chunk's rows are on disk
//   /results/<rule>/truth/samples              [N] compound truth_sample_row (initial state, status, drift)
//   /results/<rule>/truth/summary              compound summary_row per numeric column (finalize)
//   /results/<rule>/<model>/samples            [N] compound model_sample_row (errors vs truth)
//   /results/<rule>/<model>/summary            compound summary_row per numeric column (finalize)
//   /results/<rule>/<model>/error_vs_time/<metric>/{count,mean,rms,min,max,p50,p90,p99}  [T] (finalize)
//   /trajectories/sample_index  [K] uint64 the kept samples, sorted (layout.trajectory_samples; optional)
//   /trajectories/<rule>/t, /trajectories/<rule>/{truth,<model>}/{r_DC_H,v_DC_H}  [K,T] / [K,T,3] (optional)
//   /control/<rule>/samples    [N] compound control_sample_row (studies with [control] only)
//   /control/<rule>/maneuvers  [N J] compound control_maneuver_row, row sample * J + slot
//   /control/<rule>/summary    compound summary_row per numeric column of samples (finalize)
//   /control/<rule>/revolution_averages [K,R,3], /control/revolution [R]  (with trajectories)
//   /checkpoint/state_0, state_1  internal: merged error-vs-time accumulator state for --resume
//
// Crash tolerance and resume. Rows of chunk c go to rows [c C, c C + len) of every table (C = chunk_size), so the
// tables do not depend on the order in which chunks complete. append() writes a chunk's rows, flushes, marks the
// chunk in /progress/chunk_written, flushes again. The metadata cache never evicts between flushes
// and every flush is atomic (hdf5_file.hpp, hdf5_journal.hpp), so a process killed at any time leaves the last
// flushed state readable. Error-vs-time
// statistics need the per-time accumulators of every chunk, which are not in the tables: the writer merges them
// and saves the merged state (exact integers, statistics.hpp) in one of two checkpoint slots, alternately, each
// with a checksum and the list of chunks it holds, every `checkpoint_interval_s` and on close(). resume() takes
// the valid slot holding the most chunks; chunks written after it are simply computed again and their rows
// rewritten with the same values. Summary tables are written at finalize() from the merged table statistics
// (result_statistics.hpp), which a resumed writer rebuilds from the rows of its completed chunks. The final file of an
// interrupted and resumed run therefore holds the same data values as an uninterrupted one.
//
// Units: SI; the `units` attribute of every numeric dataset says which ("1" = dimensionless); compound tables
// carry a `units` string array aligned with their columns. String attributes are variable-length UTF-8. Velocities in
// the tables are rotating-frame rates unless the column name ends in _w (inertial difference on LVLH axes).
//
// File life cycle (output_file.hpp): create() builds the file under a temporary name in the same directory and
// renames it into place once the skeleton is flushed; append() checks the free space before writing and throws
// disk_space_error instead of filling the disk; resume() reads every dataset back first (every chunked dataset
// has a Fletcher32 checksum) and refuses a damaged file; close() releases the HDF5 handle even when its flush
// fails. Readers open files without HDF5's lock (the writer's own lock is output_lock), so `relmc info` works
// on a file a run is writing.
//
// Not thread-safe: one thread calls the writer (the run loop serializes chunk completion).
#pragma once

#include "relmc/engine/results/hdf5_file.hpp"
#include "relmc/engine/results/result_columns.hpp"
#include "relmc/engine/results/result_statistics.hpp"
#include "relmc/engine/results/shard.hpp"
#include "relmc/engine/statistics/statistics.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/core/constants.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace relmc {

inline constexpr std::int64_t result_schema_version = 2;

// Maneuver status codes of control_maneuver_row (0..2 as hou_control.hpp maneuver_status).
inline constexpr std::int32_t maneuver_status_none = 3; //!< no maneuver in this slot (truth failed, or past the end)

// A per-time-step metric of the model errors (e.g. {"position_error", "m"}).
struct metric_def {
    std::string name;
    std::string units;
    bool operator==(const metric_def&) const = default;
};

// What a result file holds: rules x models, the time grid, how samples are chunked.
struct result_layout {
    std::vector<std::string> rules;  //!< initialization rule ids (group names)
    std::vector<std::string> models; //!< prediction model ids (group names); "truth" is reserved
    std::vector<double> time;        //!< [time_units] grid, shared by every sample
    std::string time_units = "s";    //!< "s", or "orbit" when the grid is in chief orbits
    std::uint64_t n_samples = 0;     //!< [-] N
    std::uint64_t chunk_size = 0;    //!< [-] samples per chunk C; chunk c = samples [c C, min((c+1) C, N))
    std::uint64_t sweep_points = 1;  //!< [-] G; sample i is at sweep point i div (N / G) (N a multiple of G)
    std::vector<metric_def> time_metrics{{"position_error", "m"}}; //!< per-time-step error statistics
    //! [-] the samples whose trajectories are stored, sorted: row j of the /trajectories datasets is sample
    //! trajectory_samples[j] (/trajectories/sample_index; [output] trajectories, trajectory_selection.hpp)
    std::vector<std::uint64_t> trajectory_samples;
    //! [-] HDF5 chunk rows of the trajectory datasets; 0: derived from trajectory_samples when needed
    //! (result_file_format.hpp trajectory_chunk_rows)
    std::uint64_t trajectory_chunk = 0;
    int precision_bits = quantile_sketch::default_precision_bits; //!< quantile sketch precision
    std::uint64_t control_slots = 0;       //!< [-] J maneuver slots per sample; 0: the study has no [control]
    std::uint64_t control_revolutions = 0; //!< [-] R revolution windows of the stored averages (with control)

    [[nodiscard]] std::uint64_t n_chunks() const noexcept;
    [[nodiscard]] std::uint64_t chunk_first(std::uint64_t c) const noexcept { return c * chunk_size; }
    [[nodiscard]] std::uint64_t chunk_length(std::uint64_t c) const noexcept;
    [[nodiscard]] std::uint64_t n_trajectories() const noexcept { return trajectory_samples.size(); } //!< K
    // The rows [first, first + count) of the trajectory datasets that chunk c's kept samples occupy: first is the
    // lower bound of the chunk's first sample in trajectory_samples.
    struct trajectory_rows {
        std::uint64_t first = 0, count = 0;
    };
    [[nodiscard]] trajectory_rows chunk_trajectory_rows(std::uint64_t c) const noexcept;
    // The sweep points as sample groups of the statistics (result_statistics.hpp).
    [[nodiscard]] sample_groups groups() const noexcept
    {
        return {sweep_points, sweep_points > 1 ? n_samples / sweep_points : 0};
    }
    // Throws std::invalid_argument naming the offending field.
    void validate() const;
    bool operator==(const result_layout&) const = default;
};

// One swept parameter of the study (/sweep/<key>).
struct sweep_axis {
    std::string key;            //!< study key, e.g. "e", "i_deg"
    std::string units;          //!< units of `values` (the study key's: "deg" for _deg keys)
    std::vector<double> values; //!< [units] the swept values, in order
};

// A prediction model as run (/models/<name>): what the registry says of it and the option values it ran with.
struct model_record {
    std::string name, source, validity;
    std::vector<std::string> option_names; //!< the model's options, declaration order (models.hpp)
    std::vector<double> option_values;     //!< their values in this study
    //! their values as text (a choice option's name, e.g. derivatives = "gauss"; the shortest decimal otherwise);
    //! empty when read from a file written before relmc recorded it
    std::vector<std::string> option_texts{};
    bool operator==(const model_record&) const = default;
};

// Study-level description stamped into the file.
struct result_metadata {
    std::string study_name;
    std::string study_text;                   //!< full TOML text of the study
    std::uint64_t seed = 0;                   //!< [-] study seed
    std::string constants_preset;             //!< e.g. "egm2008"
    relmc::constants constants{};             //!< [SI] mu, r_e, j2 actually used
    std::string deputy_velocity = "rotating"; //!< convention of the drawn vx_mps, vy_mps, vz_mps
    //! The truth as run (/truth): the integrator's name, the requested accuracy, the forces, and the tolerances
    //! derived from them for a one-orbit circular run (each sample scales them to its own run, truth.hpp)
    std::string truth_integrator;
    double truth_accuracy = 0.0;
    std::vector<std::string> truth_forces;
    std::string truth_epoch;                       //!< [truth] epoch, UTC ISO 8601 ("" if none)
    std::vector<force_record> truth_force_records; //!< /truth/<force>: every enabled force's parameters
    double truth_rtol = 0.0, truth_rtol_chief = 0.0;
    std::vector<model_record> models;               //!< the models as run: one per layout model, in its order (/models)
    std::vector<sweep_axis> sweep;                  //!< swept parameters, nesting order (the last varies fastest)
    std::uint64_t trajectories_per_sweep_point = 0; //!< [-] [output] trajectories: K asked for a sweep point
    std::string trajectories_of = "valid";          //!< [output] trajectories_of: "valid" or "all"
    //! [-] G x S: index into sweep[s].values of sweep point g at [g * S + s] (G = product of the value counts)
    std::vector<std::uint64_t> sweep_points;
};

// One HDF5 chunk of a dataset as it is stored (filter_result_chunks): its offset in the dataset and its
// bytes after the dataset's filters (chunk_filter.hpp).
struct stored_chunk {
    std::vector<hsize_t> offset;
    std::vector<unsigned char> bytes;
};

// Everything one chunk produces, shaped by the layout; filled by the caller, handed to result_writer::append.
class chunk_data {
  public:
    chunk_data(const result_layout& layout, std::uint64_t chunk_index);

    [[nodiscard]] std::uint64_t index() const noexcept { return index_; }
    [[nodiscard]] std::uint64_t first_sample() const noexcept { return first_; }
    [[nodiscard]] std::uint64_t size() const noexcept { return size_; }

    // size() rows each; sample_index is preset to first_sample() + i, status to not_computed.
    [[nodiscard]] std::span<sample_input_row> input_rows();
    [[nodiscard]] std::span<const sample_input_row> input_rows() const;
    [[nodiscard]] std::span<model_sample_row> model_rows(std::size_t rule, std::size_t model);
    [[nodiscard]] std::span<const model_sample_row> model_rows(std::size_t rule, std::size_t model) const;
    [[nodiscard]] std::span<truth_sample_row> truth_rows(std::size_t rule);
    [[nodiscard]] std::span<const truth_sample_row> truth_rows(std::size_t rule) const;
    // Per-time-step accumulator of metric `metric` (layout.time_metrics order) for this chunk's samples.
    [[nodiscard]] time_series_accumulator& time_stats(std::size_t rule, std::size_t model, std::size_t metric);
    [[nodiscard]] const time_series_accumulator& time_stats(std::size_t rule, std::size_t model,
                                                            std::size_t metric) const;

    // Trajectories of the samples of this chunk that keep theirs (layout.trajectory_samples): j = 0 ..
    // trajectory_count() - 1 is sample trajectory_sample(j), row trajectory_row() + j of the trajectory datasets.
    // source 0 = truth, 1 + m = model m. Time-major: element [k * 3 + c]. Preset to NaN.
    [[nodiscard]] std::uint64_t trajectory_count() const noexcept { return n_traj_; }
    [[nodiscard]] std::uint64_t trajectory_row() const noexcept { return traj_row_; }
    [[nodiscard]] std::uint64_t trajectory_sample(std::size_t j) const { return traj_samples_.at(j); }
    // j of sample i (which must keep its trajectory; std::out_of_range otherwise).
    [[nodiscard]] std::size_t trajectory_slot(std::uint64_t i) const;
    [[nodiscard]] std::span<double> trajectory_t(std::size_t rule, std::size_t j);                     //!< [s] T
    [[nodiscard]] std::span<double> trajectory_r(std::size_t rule, std::size_t source, std::size_t j); //!< [m] T*3
    [[nodiscard]] std::span<double> trajectory_v(std::size_t rule, std::size_t source, std::size_t j); //!< [m/s] T*3
    [[nodiscard]] std::span<const double> trajectory_t(std::size_t rule, std::size_t j) const;
    [[nodiscard]] std::span<const double> trajectory_r(std::size_t rule, std::size_t source, std::size_t j) const;
    [[nodiscard]] std::span<const double> trajectory_v(std::size_t rule, std::size_t source, std::size_t j) const;

    // Control tables (layout.control_slots > 0; empty spans otherwise): size() rows, size() * J maneuver rows
    // (sample first_sample() + i, slot j at i * J + j; preset to status none), and the revolution averages of
    // trajectory sample j ([w * 3 + c], c = d_raan, d_arglat, d_mean_anomaly; preset to NaN).
    [[nodiscard]] std::span<control_sample_row> control_rows(std::size_t rule);
    [[nodiscard]] std::span<const control_sample_row> control_rows(std::size_t rule) const;
    [[nodiscard]] std::span<control_maneuver_row> maneuver_rows(std::size_t rule);
    [[nodiscard]] std::span<const control_maneuver_row> maneuver_rows(std::size_t rule) const;
    [[nodiscard]] std::span<double> revolution_averages(std::size_t rule, std::size_t j);
    [[nodiscard]] std::span<const double> revolution_averages(std::size_t rule, std::size_t j) const;

    // Statistics of the chunk's table rows (result_statistics.hpp), made once the rows are filled: the worker
    // that fills them calls summarize_rows() (to_chunk_data; later calls do nothing), or they arrive with the rows
    // (set_statistics: the MPI wire). result_writer::append merges them, summarizing the rows itself for a chunk
    // that was not.
    void summarize_rows();
    void set_statistics(result_statistics stats);
    [[nodiscard]] result_statistics rows_statistics() const; //!< computed from the rows now
    [[nodiscard]] bool summarized() const noexcept { return summarized_; }
    [[nodiscard]] const result_statistics& statistics() const noexcept { return table_stats_; }

    // The HDF5 chunks of the chunk's blocks, filtered by filter_result_chunks: per block of the file (in
    // the writer's order), the stored chunks, or none when the block is written through HDF5's filters.
    [[nodiscard]] const std::vector<std::vector<stored_chunk>>& stored_chunks() const noexcept { return stored_; }
    void set_stored_chunks(std::vector<std::vector<stored_chunk>> blocks) { stored_ = std::move(blocks); }

  private:
    std::size_t n_rules_, n_models_, n_metrics_, n_times_;
    std::uint64_t index_, first_, size_, n_traj_, traj_row_;
    std::vector<std::uint64_t> traj_samples_;  // the chunk's kept samples, sorted
    std::vector<sample_input_row> input_rows_; // [i]
    std::vector<model_sample_row> model_rows_; // [(r * M + m) * size + i]
    std::vector<truth_sample_row> truth_rows_; // [r * size + i]
    // [(r * M + m) * n_metrics + k], sized on first use through the non-const accessor: the runner moves its
    // own series in, so that an empty T-point copy per series is never allocated (tens of MB on a fine grid).
    std::vector<time_series_accumulator> stats_;
    int precision_bits_;
    std::size_t n_groups_;       // sweep points: the groups of every time_series_accumulator
    sample_groups groups_;       // and of the table statistics
    std::vector<double> traj_t_; // [(r * n_traj + j) * T + k]
    std::vector<double> traj_r_; // [((r * (1 + M) + s) * n_traj + j) * T * 3 + ...]
    std::vector<double> traj_v_;
    std::uint64_t n_slots_ = 0, n_revs_ = 0;
    std::vector<control_sample_row> control_rows_;    // [r * size + i]
    std::vector<control_maneuver_row> maneuver_rows_; // [(r * size + i) * J + j]
    std::vector<double> rev_avg_;                     // [((r * n_traj + j) * R + w) * 3 + c]
    result_statistics table_stats_;
    bool summarized_ = false;
    std::vector<std::vector<stored_chunk>> stored_;
};

struct writer_options {
    bool force = false;                //!< overwrite an existing file (create only)
    double checkpoint_interval_s = 10; //!< [s] min wall time between checkpoints; 0: after every chunk
    int gzip_level = 4;                //!< [-] deflate level of the datasets, 1..9
    int threads = 1;                   //!< [-] threads that compress a checkpoint (the run's)
    shard_spec shard{};                //!< create only: a part file's shard, stamped when it is created
};

// Thrown for anything wrong with a result file as a result file (exists, wrong layout, not resumable, ...).
class result_file_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};
// Thrown by result_writer::resume for a file of this study whose run is already complete (checked and verified):
// nothing to resume, which `relmc run --resume` reports as success, so that a job that always resumes (a requeued
// batch job, a run killed after its last write) ends cleanly.
class result_already_complete : public result_file_error {
  public:
    using result_file_error::result_file_error;
};

class result_writer {
  public:
    // Create a new file; refuses to overwrite an existing one unless options.force.
    [[nodiscard]] static result_writer create(const std::filesystem::path& path, const result_layout& layout,
                                              const result_metadata& meta, const writer_options& options = {});
    // Reopen an unfinished file. `layout` must equal the stored one (the message names the first difference).
    [[nodiscard]] static result_writer resume(const std::filesystem::path& path, const result_layout& layout,
                                              const writer_options& options = {});

    result_writer(result_writer&&) noexcept;
    result_writer& operator=(result_writer&&) noexcept;
    result_writer(const result_writer&) = delete;
    result_writer& operator=(const result_writer&) = delete;
    ~result_writer(); // close(), errors swallowed

    [[nodiscard]] const result_layout& layout() const noexcept { return layout_; }
    [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
    // Chunks whose rows are written and whose statistics are merged (resume: those in the checkpoint).
    [[nodiscard]] const std::vector<bool>& completed_chunks() const noexcept { return done_; }
    [[nodiscard]] std::uint64_t samples_done() const noexcept;
    [[nodiscard]] bool finalized() const noexcept { return finalized_; }

    [[nodiscard]] chunk_data make_chunk(std::uint64_t chunk_index) const { return {layout_, chunk_index}; }
    //! [-] deflate level of the file's datasets: what filter_result_chunks (below) must apply for append
    [[nodiscard]] int gzip_level() const noexcept { return options_.gzip_level; }
    // Write one completed chunk (rows, trajectories), flush, mark it, merge its per-time statistics, and
    // checkpoint if the interval has passed. Throws std::logic_error for a chunk already completed.
    void append(const chunk_data& chunk);
    // Save the merged per-time statistics now.
    void checkpoint();

    // Merged error-vs-time statistics of the completed chunks.
    [[nodiscard]] const time_series_accumulator& merged_time_stats(std::size_t rule, std::size_t model,
                                                                   std::size_t metric) const;
    // Statistics of the tables' columns over the rows of the completed chunks (merged from each appended chunk's
    // own; on resume rebuilt from the rows on disk). finalize() writes the summary tables from them.
    [[nodiscard]] const result_statistics& statistics() const noexcept { return tables_; }
    // Where the model table of (rule, model) lives; model = npos selects the rule's truth table.
    static constexpr std::size_t npos = static_cast<std::size_t>(-1);

    // All chunks complete: write summaries and error-vs-time statistics, mark the file complete, flush.
    void finalize();
    // Checkpoint if needed, flush and close. Idempotent.
    void close();

  private:
    result_writer() = default;
    [[nodiscard]] static result_writer create_skeleton(const std::filesystem::path& path, const result_layout& layout,
                                                       const result_metadata& meta, const writer_options& options);
    void init_state();
    void write_checkpoint_slot(int slot);
    void load_checkpoint();
    void restore_table_statistics();
    void write_rows(const chunk_data& chunk);

    std::filesystem::path path_;
    result_layout layout_;
    writer_options options_;
    h5::file file_;
    void require_space(std::uint64_t bytes); // throws disk_space_error (output_file.hpp)

    std::vector<bool> done_;
    std::vector<bool> written_; // mirror of /progress/chunk_written
    std::uint64_t chunks_written_ = 0, samples_written_ = 0;
    std::uint64_t last_checkpoint_bytes_ = 0;     // [bytes] size of the last checkpoint state
    std::vector<time_series_accumulator> merged_; // [(r * M + m) * n_metrics + k]
    result_statistics tables_;                    // per-sample tables, completed chunks
    int active_slot_ = -1;                        // slot holding the newest valid checkpoint
    bool dirty_ = false;                          // chunks merged since the last checkpoint
    bool finalized_ = false;
    std::chrono::steady_clock::time_point last_checkpoint_{};
};

// Filter the HDF5 chunks that the chunk's data fill completely (shuffle, deflate at gzip_level, Fletcher-32: the bytes
// HDF5 would store in a file of `layout`) into the chunk, for result_writer::append to store as they are. Thread-safe
// and no HDF5 call: worker threads call it outside the output lock, and MPI compute ranks before they send a chunk
// (the writer's level, gzip_level()), so that compression runs in parallel and never on the writer. Its HDF5 chunks
// are filtered as OpenMP tasks, which idle threads of an enclosing parallel region (the run loop's) take up.
void filter_result_chunks(const result_layout& layout, int gzip_level, chunk_data& chunk);

// Read-only access to the chunks of a result file, for joining shard parts (result_merge.hpp). `file` is open
// (h5::open_file_unlocked) and holds `layout` (read_result_layout).
//
// The rows and trajectories of chunk `chunk_index` as written; its per-time statistics are not in the file (only
// their merge over the chunks of a checkpoint is) and are left empty.
[[nodiscard]] chunk_data read_result_chunk(const h5::file& file, const result_layout& layout,
                                           std::uint64_t chunk_index);
// The valid checkpoint slot holding the most chunks (what resume() takes): its chunks and merged error-vs-time
// statistics, [(r * M + m) * n_metrics + k]. nullopt when no slot is valid.
struct result_checkpoint {
    int slot = -1;
    std::vector<bool> chunks;
    std::vector<time_series_accumulator> series;
};
[[nodiscard]] std::optional<result_checkpoint> read_result_checkpoint(const h5::file& file,
                                                                      const result_layout& layout);

// What `relmc info` prints.
struct result_info {
    // Headline of one (rule, model) pair, from its summary table (finalized files only).
    struct model_headline {
        std::string model;
        double pos_err_max_p50 = 0; //!< [m] median over the valid samples of the per-sample maximum position error
        double pos_err_max_p90 = 0; //!< [m]
    };
    // Per rule: samples by status (from the truth table's status column) and the models' headlines.
    struct rule_headline {
        std::string rule;
        std::vector<std::pair<std::int32_t, std::uint64_t>> status_counts; //!< (status code, rows), ascending
        std::vector<model_headline> models;                                //!< empty until finalized
    };
    std::filesystem::path path;
    std::int64_t schema_version = 0;
    std::string engine_version, engine_commit, creation_time, completion_time, study_name, status;
    std::uint64_t seed = 0;
    std::uint64_t samples_total = 0, samples_done = 0, chunks_total = 0, chunks_done = 0, chunk_size = 0;
    std::uint64_t n_trajectories = 0;
    std::vector<std::string> rules, models;
    std::string truth_integrator;                  //!< /truth (empty in files written before it was recorded)
    double truth_accuracy = 0.0;                   //!< [-]
    std::vector<std::string> truth_forces;         //!< names of the force registry
    std::string truth_epoch;                       //!< /truth epoch ("" if none or not recorded)
    std::vector<force_record> truth_force_records; //!< /truth/<force> (empty in files written before them)
    std::vector<model_record> model_records;       //!< /models (empty in files written before it was recorded)
    std::vector<double> time;
    std::string time_units;
    std::vector<rule_headline> headlines; //!< [rule]
    std::vector<h5::object_description> objects;
};

// Read the description of a result file (throws result_file_error if it is not one).
[[nodiscard]] result_info read_result_info(const std::filesystem::path& path);
// One screen: study, provenance, progress, rules, models, time grid, and per rule the samples by status and the
// median / p90 of the maximum position error of its best and worst model.
void print_result_summary(const result_info& info, std::ostream& out);
// Every dataset with shape, type and units.
void print_result_datasets(const result_info& info, std::ostream& out);
// The layout stored in a file (what resume() compares against).
[[nodiscard]] result_layout read_result_layout(const std::filesystem::path& path);
// The study TOML stored in /study/text.
[[nodiscard]] std::string read_study_text(const std::filesystem::path& path);
// [bytes] upper estimate of the size of a complete file of this layout (uncompressed data plus indexes).
[[nodiscard]] std::uint64_t estimate_file_bytes(const result_layout& layout);
// Read every dataset back (Fletcher32 checksums, decompression; the checkpoint slots have their own checksum).
// Throws result_file_error naming the first damaged dataset. Needs no lock: works on a file being written.
void verify_result_file(const std::filesystem::path& path);

} // namespace relmc
