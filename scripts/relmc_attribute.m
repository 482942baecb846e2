% relmc_attribute(FILE, OBJECT, NAME): an HDF5 attribute of a relmc result file in Octave, which cannot read
% attributes itself (Octave 7's load reads datasets only, and it has no h5readatt). Reads it through h5dump (Debian's
% hdf5-tools) with doubles printed to 17 significant digits, so numbers come back exactly:
%   u = relmc_attribute('result.h5', '/time/t', 'units')          % 'orbit' or 's'
%   r = relmc_attribute('result.h5', '/', 'rules')                % cell array of char
%   q = relmc_attribute('result.h5', '/', 'quantile_relative_accuracy')
% A string attribute is a char (one value) or a cell array of char; a numeric one a column vector.
% Tested by tests/octave/run_octave_readback.sh (docs/hdf5-schema.md, "Octave").
function v = relmc_attribute(file, object, name)
  path = [regexprep(object, '/+$', '') '/' name];
  [status, out] = system(sprintf('h5dump -m %%.17g -a ''%s'' ''%s''', path, file));
  if status ~= 0
    error('relmc_attribute: h5dump found no attribute %s in %s: %s', path, file, strtrim(out));
  end
  lines = strsplit(out, "\n");
  first = find(~cellfun(@isempty, regexp(lines, '^\s*DATA \{')), 1);
  if isempty(first)
    error('relmc_attribute: no DATA in h5dump output for %s', path);
  end
  body = '';
  for k = first + 1:numel(lines)
    if ~isempty(regexp(lines{k}, '^\s*\}', 'once')), break; end
    body = [body ' ' regexprep(lines{k}, '^\s*\([0-9,]+\):\s*', '')];
  end
  if any(body == '"')
    v = regexp(body, '"((?:[^"\\]|\\.)*)"', 'tokens');
    v = cellfun(@(c) c{1}, v, 'UniformOutput', false)';
    if numel(v) == 1, v = v{1}; end
  else
    v = str2double(strsplit(strtrim(body), ','))(:);
  end
end
