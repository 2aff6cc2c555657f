# Files written safely: whole or not at all (a temporary file renamed when
# complete), journals of rows flushed one by one, every write checked, and
# output folders claimed by the command that writes them. POSIX only.
mearm_add_library(io SOURCES atomic_file.cc captured_stderr.cc journal.cc output_dir.cc)
