" ReGuS programs.
autocmd BufRead,BufNewFile *.regus setfiletype regus
