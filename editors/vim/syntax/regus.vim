" Vim syntax file
" Language: ReGuS (robot programs of regusc; grammar/regus.pest in the regusc repository)
" Filenames: *.regus

if exists('b:current_syntax')
  finish
endif

syn case match

" Comments (block comments do not nest).
syn keyword regusTodo contained TODO FIXME XXX NOTE
syn match   regusLineComment "//.*$" contains=regusTodo,@Spell
syn region  regusBlockComment start="/\*" end="\*/" contains=regusTodo,@Spell

" Keywords.
syn keyword regusConditional if else
syn keyword regusRepeat      while
syn keyword regusStatement   return skip
syn keyword regusOperator    not and or
syn keyword regusBoolean     true false
syn keyword regusDef         def nextgroup=regusDefName skipwhite
syn keyword regusImport      import nextgroup=regusModule skipwhite
syn match   regusModule      contained "\<[A-Za-z_][A-Za-z0-9_]*\%(\.[A-Za-z_][A-Za-z0-9_]*\)*\>"

" Declarations of a domain module: only where a declaration starts a line.
syn match   regusDecl  "^\s*\zs\%(domain\|type\|object\|pred\|skill\)\>\ze\s\+[A-Za-z_]" nextgroup=regusDefName skipwhite
syn match   regusDefName contained "\<[A-Za-z_][A-Za-z0-9_]*\>" nextgroup=regusColon skipwhite

" Calls of skills, predicates and procedures (keywords win over these matches), parameters with
" their types, and objects as arguments.
syn match   regusCall   "\<[A-Za-z_][A-Za-z0-9_]*\ze\s*("
syn match   regusParam  "\<[A-Za-z_][A-Za-z0-9_]*\ze\s*:" nextgroup=regusColon skipwhite
syn match   regusColon  contained ":" nextgroup=regusType skipwhite
syn match   regusType   contained "\<[A-Za-z_][A-Za-z0-9_]*\>"
syn match   regusObject "\<[A-Za-z_][A-Za-z0-9_]*\>\ze\s*[,)]"

" Annotations and sketch holes.
syn match   regusAnnotation "@\%(pre\|post\)\>"
syn match   regusBadAnnotation "@\%(\%(pre\|post\)\>\)\@![A-Za-z_]*"
syn match   regusHole "??[A-Za-z0-9_]*"

hi def link regusTodo          Todo
hi def link regusLineComment   Comment
hi def link regusBlockComment  Comment
hi def link regusConditional   Conditional
hi def link regusRepeat        Repeat
hi def link regusStatement     Statement
hi def link regusOperator      Operator
hi def link regusBoolean       Boolean
hi def link regusDef           Keyword
hi def link regusImport        Include
hi def link regusModule        Identifier
hi def link regusDecl          StorageClass
hi def link regusDefName       Function
hi def link regusCall          Function
hi def link regusParam         Identifier
hi def link regusColon         Delimiter
hi def link regusObject        Constant
hi def link regusType          Type
hi def link regusAnnotation    PreProc
hi def link regusBadAnnotation Error
hi def link regusHole          Special

let b:current_syntax = 'regus'
