# The batch of workflow/Snakefile: give your own with --configfile FILE,
# or single values with --config out=DIR.
manifest: manifest.csv   # path,fps,mm_per_px,side[,masks] (glissando run --manifest)
out: out                 # the batch's folder, as glissando run --out
glissando: glissando     # the program (a path, or found on PATH)
options: ""              # more options for every recording, e.g. "--mm-per-px 0.04"
