// The cross-sample statistics of a result file's per-sample tables: one scalar_accumulator per column of a table
// (result_columns.hpp), over the rows with status 0.
//
// Computed once, where the rows are made: the worker that converts a chunk into its rows (to_chunk_data) adds
// them to the chunk's result_statistics; the writer merges each chunk's once (result_writer::append) and writes
// the summary tables from the merged state at finalize. A resumed writer rebuilds the merged state from the rows
// of the completed chunks in the file with the same add_rows, so that it holds exactly what an uninterrupted run
// would. Exact sums and fixed-boundary histograms (statistics.hpp) make merging order-independent: the summaries
// are the same bits however the rows were split into chunks, threads, processes or runs.
#pragma once

#include "relmc/engine/results/result_columns.hpp"
#include "relmc/engine/statistics/statistics.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace relmc {

// How the samples split into groups whose statistics are also kept on their own (the sweep points): sample i is in
// group min(i div size, count - 1). The default is one group of every sample.
struct sample_groups {
    std::uint64_t count = 1; //!< [-] G
    std::uint64_t size = 0;  //!< [-] samples per group (0: every sample in group 0)
    [[nodiscard]] std::uint64_t of(std::uint64_t sample) const noexcept
    {
        return size == 0 || count <= 1 ? 0 : std::min(sample / size, count - 1);
    }
    bool operator==(const sample_groups&) const = default;
};

// Statistics of every column of one table: the f64 columns' accumulators hold the values of the rows with status
// 0 (NaN / inf in nonfinite_count()); the integer columns' stay empty. `excluded` counts the rows with status != 0.
// With more than one sample group (sweep points), each group's statistics are kept as well (made when the group's
// first row arrives), beside the pooled ones.
class table_statistics {
  public:
    table_statistics() = default;
    table_statistics(std::span<const column_def> columns, int precision_bits, sample_groups groups = {});

    // Add rows of the table whose column list is `columns` (the one this was made with).
    template <class Row> void add_rows(std::span<Row> rows)
    {
        for (const Row& row : rows) add_row(&row, row.status, groups_.of(row.sample_index));
    }
    // Throws std::invalid_argument if the column counts or precisions differ.
    void merge(const table_statistics& other);

    [[nodiscard]] std::size_t size() const noexcept { return acc_.size(); }
    [[nodiscard]] const scalar_accumulator& column(std::size_t i) const { return acc_.at(i); }
    template <class Index>
    requires std::is_enum_v<Index>
    [[nodiscard]] const scalar_accumulator& operator[](Index i) const { return column(static_cast<std::size_t>(i)); }
    [[nodiscard]] std::uint64_t excluded() const noexcept { return excluded_; }
    [[nodiscard]] const sample_groups& groups() const noexcept { return groups_; }
    // Group g's statistics of column i (empty when the group holds no row, or with one group: use column(i)).
    [[nodiscard]] scalar_accumulator group_column(std::uint64_t g, std::size_t i) const;
    [[nodiscard]] std::uint64_t group_excluded(std::uint64_t g) const;

    [[nodiscard]] bool operator==(const table_statistics& other) const noexcept;
    void serialize(std::vector<std::uint64_t>& out) const;
    // Consumes words from the front of `in`; the result refers to `columns` (checked against the stored count).
    [[nodiscard]] static table_statistics deserialize(std::span<const std::uint64_t>& in,
                                                      std::span<const column_def> columns, int precision_bits,
                                                      sample_groups groups = {});

  private:
    void add_row(const void* row, std::int32_t status, std::uint64_t group);

    std::span<const column_def> columns_;
    int precision_bits_ = quantile_sketch::default_precision_bits;
    std::vector<scalar_accumulator> acc_; //!< [column]
    std::uint64_t excluded_ = 0;
    sample_groups groups_;
    std::vector<std::vector<scalar_accumulator>> group_acc_; //!< [group][column] (G > 1; empty: no row yet)
    std::vector<std::uint64_t> group_excluded_;              //!< [group] (G > 1)
};

// The statistics of every summarized table of a result file (or of one chunk of it).
struct result_statistics {
    result_statistics() = default;
    // Empty statistics for rules x models (with the control tables when `control`).
    result_statistics(std::size_t rules, std::size_t models, bool control, int precision_bits,
                      sample_groups groups = {});

    std::size_t n_models = 0;
    std::vector<table_statistics> model;   //!< [rule * n_models + model]: /results/<rule>/<model>/samples
    std::vector<table_statistics> truth;   //!< [rule]: /results/<rule>/truth/samples
    std::vector<table_statistics> control; //!< [rule]: /control/<rule>/samples; empty without [control]

    [[nodiscard]] const table_statistics& of_model(std::size_t rule, std::size_t m) const
    {
        return model.at(rule * n_models + m);
    }
    [[nodiscard]] table_statistics& of_model(std::size_t rule, std::size_t m) { return model.at(rule * n_models + m); }
    // Throws std::invalid_argument if the shapes differ.
    void merge(const result_statistics& other);
    [[nodiscard]] bool operator==(const result_statistics& other) const = default;
    void serialize(std::vector<std::uint64_t>& out) const;
    // The shape (rules, models, control) is checked against the words; throws std::invalid_argument.
    [[nodiscard]] static result_statistics deserialize(std::span<const std::uint64_t>& in, std::size_t rules,
                                                       std::size_t models, bool control, int precision_bits,
                                                       sample_groups groups = {});
};

} // namespace relmc
