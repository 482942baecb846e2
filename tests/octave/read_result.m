% Reads a relmc result file with Octave's own load (Octave 7 has no h5read): every numeric dataset and the study
% text load as a nested struct; compound tables (the per-sample and summary tables) are skipped with a warning,
% since Octave's HDF5 reader has no compound types. Run by tests/octave/run_octave_readback.sh:
%   octave --no-gui -q --eval "read_result('FILE.h5', 'RULE', 'MODEL', T, K)"
% T, K: the expected number of time points and of stored trajectories.
function read_result(file, rule, model, T, K)
  warning('off', 'all');
  s = load(file);
  assert(isfield(s, 'time') && isfield(s, 'results') && isfield(s, 'study'), 'load did not read the whole file');
  t = s.time.t;
  assert(numel(t) == T, sprintf('/time/t has %d points, expected %d', numel(t), T));
  assert(all(diff(t) > 0), '/time/t not increasing');
  e = s.results.(rule).(model).error_vs_time.position_error;
  assert(numel(e.p90) == T && numel(e.count) == T, 'error_vs_time length');
  ok = e.count > 0;
  q = [e.min(:), e.p1(:), e.p5(:), e.p25(:), e.p50(:), e.p75(:), e.p90(:), e.p95(:), e.p99(:), e.max(:)];
  assert(all(all(diff(q(ok, :), 1, 2) >= 0)), 'quantile order min <= p1 <= .. <= p99 <= max');
  assert(abs(s.constants.mu - 3.986004415e14) < 1, 'mu');
  assert(ischar(s.study.text) && ~isempty(strfind(s.study.text, '[study]')), 'study text');
  if K > 0
    r = s.trajectories.(rule).truth.r_DC_H;          % HDF5 [K, T, 3] reads as [3, T, K] (column-major)
    assert(isequal(size(r), [3, T, K]), sprintf('r_DC_H size %s', mat2str(size(r))));
    rt = s.trajectories.(rule).t;                    % [T, K], seconds
    assert(isequal(size(rt), [T, K]), 'trajectory t size');
    assert(all(isfinite(r(:, 1, 1))), 'trajectory of sample 0 at t = 0');
  end
  printf('octave read_result: %s ok (%d time points, p90 at the end %.4g m)\n', file, T, e.p90(end));
end
