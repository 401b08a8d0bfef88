# luz as a pre-commit hook (https://pre-commit.com): `luz validate` on the staged shader files,
# which are passed as arguments. The hook runs the installed `luz` (docs/ci.md says how to
# install it); it finds the project's luz.toml upward from the repository's root.
- id: luz-validate
  name: luz validate
  description: Validate the staged GLSL shaders in every permutation their luz.toml spans.
  entry: luz validate
  language: system
  files: \.(vert|frag|comp|geom|tesc|tese|task|mesh|rgen|rint|rahit|rchit|rmiss|rcall|glsl|inc|h|vs|fs)$
  require_serial: true
