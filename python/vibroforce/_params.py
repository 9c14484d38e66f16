"""The model parameters: Params, with the CLI's names, checks and INI files.

Every field of the 1-D pushing model (docs/model.md section 1) under its SI
name, the friction law's shorthands, the strict INI reader of ``--params``
and its checks: all of it is the CLI's own code (src/cli), reached through
the extension, so a Params means what the same settings mean to
``vibroforce``.
"""
import numbers
import os

from . import _vibroforce as _ext

# (column, flag name, INI section, INI key, unit) of every field, in the
# library's order (vf_param_field)
FIELDS = _ext.fields
COLUMNS = tuple(f[0] for f in FIELDS)
_FLAG_OF_COLUMN = {f[0]: f[1] for f in FIELDS}
# the shorthands: mu, mu_forward, mu_backward, mu_static, mu_kinetic, object_mu
_FLAG_OF_ALIAS = {a[0].replace("-", "_"): a[0] for a in _ext.aliases}
_DEFAULTS = _ext.defaults()


def _real(name, value, where):
    """A real number (not a bool, a string or a complex number) as a float."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{where}: {name} must be a real number, got {value!r}")
    return float(value)


class Params:
    """The platform, manipulator and object of the model, SI units.

    Fields (keywords; unset fields keep the paper's Tables I and II):
    ``M_kg`` platform mass (kg), ``m_kg`` imbalance mass of one of the two
    motors (kg), ``r_m`` eccentricity (m), ``g_m_s2`` gravity (m/s^2),
    ``k_n_per_m`` manipulator stiffness (N/m), ``b_n_s_per_m`` its damping
    (N s/m), ``omega_rad_s`` motor speed (rad/s), ``object_mass_kg``
    (kg), the platform's friction ``mu_static_forward``,
    ``mu_kinetic_forward``, ``mu_static_backward``, ``mu_kinetic_backward``
    and the object's ``object_mu_static``, ``object_mu_kinetic``
    (dimensionless, 0 <= kinetic <= static). Shorthands as the CLI's flags:
    ``mu`` (all six coefficients), ``mu_forward``, ``mu_backward``,
    ``mu_static``, ``mu_kinetic``, ``object_mu``; the more specific setting
    wins whatever the order, and two of one level naming one coefficient
    are refused.

    Bad values raise ValueError with the CLI's message (a negative mass, a
    kinetic coefficient above its static one, a speed at or above lift-off,
    NaN); an unknown keyword or a value that is not a real number raises
    TypeError.

    Example::

        >>> p = Params(k_n_per_m=150, b_n_s_per_m=0.01, mu_forward=0.4, mu_backward=0.6)
        >>> p.mu_static_backward
        0.6
        >>> Params(M_kg=-1)
        Traceback (most recent call last):
        ...
        ValueError: M_kg: must be > 0 kg, got -1
    """

    __slots__ = ("_values", "_given", "_kwargs")

    def __init__(self, **fields):
        settings = []
        for key, value in fields.items():
            flag = _FLAG_OF_COLUMN.get(key) or _FLAG_OF_ALIAS.get(key)
            if flag is None:
                raise TypeError(
                    f"Params: unknown field {key!r} (fields: {', '.join(COLUMNS)}; "
                    f"shorthands: {', '.join(_FLAG_OF_ALIAS)})")
            settings.append((flag, _real(key, value, "Params"), key))
        values, given = _ext.params_make(settings)
        self._values = values
        self._given = frozenset(c for i, c in enumerate(COLUMNS) if given & (1 << i))
        self._kwargs = dict(fields)

    # ---- access -----------------------------------------------------------
    def __getattr__(self, name):
        try:
            return self._values[COLUMNS.index(name)]
        except ValueError:
            raise AttributeError(f"Params has no field {name!r}") from None

    @property
    def given(self):
        """The fields set explicitly (by a keyword, a shorthand or the file)."""
        return self._given

    @property
    def values(self):
        """Every field's value, in the library's order (COLUMNS)."""
        return self._values

    def to_dict(self):
        """{field: value} of every field, SI units."""
        return dict(zip(COLUMNS, self._values))

    def replace(self, **changes):
        """A new Params: these settings on top of the ones this was made with."""
        return Params(**{**self._kwargs, **changes})

    def _settings(self):
        """The given fields as CLI settings (name, value, origin)."""
        return [(_FLAG_OF_COLUMN[c], self._values[COLUMNS.index(c)], c) for c in COLUMNS
                if c in self._given]

    def __eq__(self, other):
        return isinstance(other, Params) and self._values == other._values

    def __hash__(self):
        return hash(self._values)

    def __repr__(self):
        inner = ", ".join(f"{c}={self._values[i]!r}" for i, c in enumerate(COLUMNS)
                          if c in self._given)
        return f"Params({inner})"

    # ---- INI files ----------------------------------------------------------
    @classmethod
    def from_ini(cls, path):
        """Reads a ``--params`` INI file as every command reads it.

        Sections ``[platform]`` (M m r g omega and the friction keys),
        ``[manipulator]`` (k b), ``[object]`` (mass mu_static mu_kinetic),
        read strictly (README "INI files"). Raises ValueError with the
        CLI's message ("p.ini:3: ...") for bad content, OSError when the
        file cannot be read.

        Example::

            >>> p = Params.from_ini("studies/paper_calibration.ini")  # doctest: +SKIP
        """
        values, given = _ext.params_from_ini(os.fspath(path))
        return cls(**{c: values[i] for i, c in enumerate(COLUMNS) if given & (1 << i)})

    def to_ini(self, path=None):
        """Writes every field as a ``--params`` file (values to 17 digits).

        Returns the text; with ``path`` also writes it there. The file reads
        back to an equal Params (``Params.from_ini``) and means the same to
        every ``vibroforce`` command.

        Example::

            >>> text = Params(k_n_per_m=150).to_ini()
            >>> "[manipulator]" in text
            True
        """
        lines = ["; vibroforce params (SI units), written by vibroforce.Params.to_ini"]
        for section in ("platform", "manipulator", "object"):
            lines.append(f"[{section}]")
            for i, f in enumerate(FIELDS):
                if f[2] == section:
                    lines.append(f"{f[3]} = {self._values[i]!r}")
        text = "\n".join(lines) + "\n"
        if path is not None:
            with open(path, "w", encoding="ascii") as fh:
                fh.write(text)
        return text


def defaults():
    """The default Params (the paper's Tables I and II)."""
    return Params()


def liftoff_rad_s(params):
    """omega at which the drive lifts the platform (A = W), rad/s."""
    return _ext.liftoff(params.values)


DEFAULT_VALUES = _DEFAULTS
