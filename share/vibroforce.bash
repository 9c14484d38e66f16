# bash completion for vibroforce: the commands, and each command's flags as
# its own --help lists them (so completion offers exactly the flags the
# command accepts). Installed into bash-completion's completions folder.
_vibroforce()
{
    local cur prev cmd
    cur=${COMP_WORDS[COMP_CWORD]}
    prev=${COMP_WORDS[COMP_CWORD-1]}
    if [ "$COMP_CWORD" -eq 1 ]; then
        local cmds
        cmds=$("${COMP_WORDS[0]}" --help 2>/dev/null |
            awk '/^Commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { exit }')
        COMPREPLY=($(compgen -W "$cmds --help --version" -- "$cur"))
        return
    fi
    cmd=${COMP_WORDS[1]}
    case "$prev" in
        --params|--study|--data|--trace|--out|--plot|--points|--covariance|--design)
            COMPREPLY=($(compgen -f -- "$cur"))
            return ;;
        --target) COMPREPLY=($(compgen -W "wall object none" -- "$cur")); return ;;
        --quantity) COMPREPLY=($(compgen -W "steady kc omega onset design locomotion" -- "$cur")); return ;;
        --sampling) COMPREPLY=($(compgen -W "sobol mc" -- "$cur")); return ;;
        --minimize) COMPREPLY=($(compgen -W "ripple omega stress" -- "$cur")); return ;;
        --linear-solver) COMPREPLY=($(compgen -W "sparse_schur sparse_normal_cholesky dense_qr" -- "$cur")); return ;;
    esac
    if [[ "$cur" == -* ]]; then
        local flags
        flags=$("${COMP_WORDS[0]}" "$cmd" --help 2>/dev/null | grep -E '^  (-h, )?--' |
            grep -oE -- '--[a-zA-Z][a-zA-Z0-9-]*' | sort -u)
        COMPREPLY=($(compgen -W "$flags" -- "$cur"))
        return
    fi
    COMPREPLY=($(compgen -f -- "$cur"))
}
complete -F _vibroforce vibroforce
