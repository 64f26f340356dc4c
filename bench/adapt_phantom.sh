# Sourced by bench/adapt_loop.sh and bench/adapt_reference.sh (in WORKDIR, with $lumen, $work and t() set):
# makes raw.stl and rep.vtp, the arch phantom of the loop study and its repair, unless WORKDIR has them.
# the phantom: one smooth geometry for every mesh (docs/adapt.md, session 7): with the default noisy voxel phantom
# (-phantom_noise 0.25 at 0.5 mm, 2 mm features) each remesh level follows a different part of the noise, i.e. a
# different wall; the options are kept in WORKDIR/phantom.opts and a WORKDIR made with other ones is refused
# (a WORKDIR without that file but with raw.stl/rep.vtp is the session 5-6 default noisy phantom, options "")
popts=${PHANTOM_OPTS--phantom_noise 0 -phantom_spacing 0.25 -phantom_blur 2}
if [ -s phantom.opts ]; then have=$(cat phantom.opts); elif [ -s raw.stl ] || [ -s rep.vtp ]; then have=""; else have=$popts; fi
if [ "$have" != "$popts" ]; then
  echo "$0: $work was made with phantom options '$have', asked for '$popts' (PHANTOM_OPTS): use another WORKDIR" >&2; exit 1
fi
[ -s raw.stl ] || [ -s rep.vtp ] || t phantom "$lumen" phantom arch $popts -o raw.stl > phantom.log 2>&1
[ -s phantom.opts ] || [ -z "$popts" ] || echo "$popts" > phantom.opts
echo "$(basename "$0"): phantom arch ${popts:-(defaults: noisy wall)}"
[ -s rep.vtp ] || t repair "$lumen" repair raw.stl -o rep.vtp > repair.log 2>&1
